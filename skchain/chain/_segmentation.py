"""The chain's first steps: segment the trajectories into parts, reject outliers."""

import numpy as np
from sklearn.base import clone

from ..cluster import ArticulatedMotionClustering
from ..outliers import SubspaceRANSAC
from ..utils import OUTLIER, warn_degenerate_trajectories


def make_segmenter(segmenter, n_clusters, random_state, n_jobs):
    """The segmenter to fit: None for ``"precomputed"``, the default for None, else a clone."""
    if segmenter == "precomputed":
        return None
    if segmenter is None:
        return ArticulatedMotionClustering(n_clusters, random_state=random_state, n_jobs=n_jobs)
    return clone(segmenter)


def make_outlier_rejector(outlier_rejector, segmenter, random_state):
    """The outlier rejector to fit, or None to keep every trajectory."""
    if outlier_rejector == "passthrough":
        return None
    if outlier_rejector is None:
        if segmenter == "precomputed":
            # The segment column comes with its outliers already marked.
            return None
        return SubspaceRANSAC(random_state=random_state)
    return clone(outlier_rejector)


def segment(segmenter, gaps, column):
    """The segmenter's labels (or the segment column's), -1 for tracks observed too briefly.

    Trajectories observed in too few frames are not shown to the
    segmenter; the others are shown with their gaps filled
    (:func:`~skchain.missing.read_gaps`). ``segmenter`` None reads the
    labels from ``column``.
    """
    warn_degenerate_trajectories(gaps.filled[gaps.kept])
    if segmenter is None:
        return np.where(gaps.kept, column, OUTLIER)
    labels = np.full(len(gaps.kept), OUTLIER)
    labels[gaps.kept] = fit_segmenter(segmenter, gaps.filled[gaps.kept], gaps.weights[gaps.kept]).labels_
    return labels


def fit_segmenter(segmenter, rows, observed):
    """``segmenter`` fitted to the complete ``rows``, some of whose entries were filled.

    An :class:`~skchain.cluster.ArticulatedMotionClustering` is also told
    which entries were seen (``observed``, 1 where seen): a fill follows
    the parts it was made from, so it judges its ensemble on the seen
    entries. Any other segmenter gets the filled rows only.
    """
    if isinstance(segmenter, ArticulatedMotionClustering) and not observed.all():
        return segmenter._fit_filled(rows, observed)
    return segmenter.fit(rows)


def reject_outliers(rejector, X, filled, kept, labels):
    """Labels after ``rejector`` (None: unchanged), fitted to the ``kept`` (long enough) rows.

    ``X`` holds the trajectories with their gaps (``NaN``), ``filled`` the
    same with the gaps filled. A :class:`~skchain.SubspaceRANSAC` is given
    both: it samples on the ``kept`` rows' fill (all of them, whatever
    share of the clip they span) and judges each on what was observed of
    it. Any other rejector is fitted to the filled rows.
    """
    if rejector is None:
        return labels
    labels = labels.copy()
    if isinstance(rejector, SubspaceRANSAC):
        fitted = rejector._fit(X[kept], labels[kept], filled=filled[kept])
    else:
        fitted = rejector.fit(filled[kept], labels[kept])
    labels[kept] = np.asarray(fitted.labels_)
    return labels
