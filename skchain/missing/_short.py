"""Labels for the tracks not segmented (too short), from what was seen of them."""

import warnings

import numpy as np

from ..utils import OBSERVED_ROUNDING
from ._assign import label_on_observed, observed_fit, segment_noise
from ._local import overlap_neighbors

# Quantile of a segment's own segmented tracks' misfit (residual energy per
# degree of freedom, in noise units) up to which a short track may join it:
# the worst of them, since the segmented tracks are kept however badly they
# fit.
MEMBER_QUANTILE = 1.0

# Segmented tracks nearest in the image (over the frames both are seen) whose
# segments weigh in, as a prior, on a short track's choice among the
# segments it fits: image neighbors mostly move together. On the tuning
# half of KT3DMoSeg, mean misclassification 20.3% without, 19.4% with 16.
PRIOR_NEIGHBORS = 16


def label_short_tracks(gaps, labels, bases, means=None):
    """Labels of all tracks: the segmented ones' as given, the others' from their observed frames.

    Each segment's noise per coordinate is measured on its segmented
    tracks' observed entries (a robust mean of their residual energy per
    degree of freedom). Every other track joins, among the segments whose
    subspaces fit its observed entries within the chi-square bound of its
    own degrees of freedom (or as well as their worst segmented track), the
    one it fits best, weighed by how many of its image neighbors are in
    each; it gets -1 when none fits or when it has no degree of freedom
    (with a warning saying which).

    Parameters
    ----------
    gaps : GappyTrajectories
        The tracks (:func:`read_gaps`); the segmented ones are ``gaps.kept``.
    labels : ndarray of int, shape (n_segmented,)
        Segment of each segmented track (-1 allowed: not a member).
    bases : sequence of ndarray of shape (n_features, dim_k)
    means : sequence of ndarray of shape (n_features,), default=None
        A point of each segment's subspace (None: linear subspaces; ``NaN``
        for an empty segment).

    Returns
    -------
    labels : ndarray of int, shape (n_trajectories,)

    Examples
    --------
    Two lines through the origin, ten tracks on each; two more tracks are
    seen in 3 of 20 frames only (too short a span to segment):

    >>> import numpy as np
    >>> from skchain.missing import label_short_tracks, read_gaps
    >>> rng = np.random.default_rng(0)
    >>> bases = [np.linalg.qr(rng.normal(size=(40, 1)))[0] for _ in range(2)]
    >>> X = np.vstack([rng.normal(size=(11, 1)) @ b.T for b in bases])
    >>> X += 1e-3 * rng.normal(size=X.shape)
    >>> X[[10, 21], 6:] = np.nan
    >>> gaps = read_gaps(X, dim=1)
    >>> int(gaps.kept.sum())
    20
    >>> segments = np.repeat([0, 1], 10)  # what a segmenter found for the 20
    >>> label_short_tracks(gaps, segments, bases)[[10, 21]]
    array([0, 1])
    """
    segmented, weights, values = gaps.kept, gaps.weights, gaps.observed_values
    if segmented.all():
        return np.asarray(labels)
    energy, dof = observed_fit(values[segmented], weights[segmented], bases, means)
    noise = np.full(len(bases), np.nan)
    loosest = np.zeros(len(bases))
    for k in range(len(bases)):
        members = (labels == k) & (dof[:, k] > 0)
        if members.any():
            # The subspace was fitted to these tracks, which pulls it
            # towards each of them: their residuals lose the degrees of
            # freedom of the fit (a mean and dim directions from m tracks).
            fitted = np.count_nonzero(members) - bases[k].shape[1] - 1
            noise[k] = (
                segment_noise(energy[members, k], dof[members, k])
                * np.count_nonzero(members)
                / max(fitted, 1)
            )
            # The segmented tracks are all kept, however badly they fit: a
            # short track that fits as well as they do (per degree of
            # freedom) is kept too.
            per_dof = energy[members, k] / np.maximum(noise[k], np.finfo(float).tiny) / dof[members, k]
            loosest[k] = np.quantile(per_dof, MEMBER_QUANTILE)
    floor = _noise_floor(values, weights)
    out = np.full(len(segmented), -1)
    out[segmented] = labels
    rest = np.flatnonzero(~segmented)
    if rest.size:
        energy, dof = observed_fit(values[rest], weights[rest], bases, means)
        prior = _neighbor_prior(gaps, rest, labels, len(bases))
        out[rest], too_short = label_on_observed(
            energy, dof, noise, floor=floor, per_dof=loosest, log_prior=prior
        )
        _warn_unlabeled(out[rest] < 0, too_short, len(out), _largest_dim(bases))
    return out


def _noise_floor(values, weights):
    """Least noise variance per coordinate of any segment: exact data leave none to measure.

    ``OBSERVED_ROUNDING`` of the spread of all observed coordinates.
    """
    seen = values[weights > 0]
    return (OBSERVED_ROUNDING * np.sqrt(np.mean((seen - seen.mean()) ** 2))) ** 2 if seen.size else 0.0


def _neighbor_prior(gaps, queries, labels, n_segments):
    """Log share of each segment among a track's nearest segmented tracks (add-one smoothed)."""
    segmented = np.flatnonzero(gaps.kept)
    n_neighbors = min(PRIOR_NEIGHBORS, segmented.size)
    if n_neighbors == 0:
        return None
    points = gaps.filled.reshape(len(gaps.kept), -1, 2)
    neighbors, distances = overlap_neighbors(
        points, gaps.observed, n_neighbors, queries=queries, candidates=segmented
    )
    index = np.full(len(gaps.kept), -1)
    index[segmented] = labels
    near = index[neighbors]
    near[~np.isfinite(distances)] = -1  # not seen together long enough to compare
    counts = np.stack([np.count_nonzero(near == k, axis=1) for k in range(n_segments)], axis=1)
    return np.log((counts + 1.0) / (counts.sum(axis=1, keepdims=True) + n_segments))


def _largest_dim(bases):
    """The dimension a track's observed coordinates must exceed to tell every segment apart."""
    return max((int(basis.shape[1]) for basis in bases), default=0)


def _warn_unlabeled(unlabeled, too_short, n_tracks, dim):
    if not unlabeled.any():
        return
    n_short = int(np.count_nonzero(too_short))
    n_misfit = int(np.count_nonzero(unlabeled & ~too_short))
    parts = []
    if n_short:
        parts.append(
            f"{n_short} are observed in too few frames to tell one "
            f"{dim}-dimensional motion subspace from another (2 * frames <= {dim})"
        )
    if n_misfit:
        parts.append(f"{n_misfit} fit no segment's subspace where they were observed")
    warnings.warn(
        f"{int(np.count_nonzero(unlabeled))} of {n_tracks} trajectories are labeled -1 "
        f"(outliers): {' and '.join(parts)}.",
        UserWarning,
    )


def keep_fitting_short_tracks(gaps, given, inliers, segments, bases):
    """Given labels of the tracks not segmented, kept where their observed frames fit that segment.

    The rule of :func:`label_short_tracks`, each track tested against its
    own (given) segment only: an outlier rejector's version. A segment's
    noise is measured on its inliers; a track fits when it is within the
    chi-square bound of its degrees of freedom, or fits as well as the
    segment's worst inlier.

    Parameters
    ----------
    gaps : GappyTrajectories
        The tracks (:func:`read_gaps`); the segments were fitted on
        ``gaps.kept``.
    given : ndarray of int, shape (n_trajectories,)
        Each track's segment label (-1: none).
    inliers : ndarray of int, shape (n_trajectories,)
        The fitted labels of the segmented tracks (-1 for their outliers);
        ignored elsewhere.
    segments : ndarray of shape (n_segments,)
        Label of each fitted segment.
    bases : sequence of ndarray of shape (n_features, dim_k)
        Each segment's (linear) subspace.

    Returns
    -------
    labels : ndarray of int, shape (n_trajectories,)
        ``inliers`` on the segmented tracks; on the others the given label
        where it fits, else -1.
    """
    segmented, weights, values = gaps.kept, gaps.weights, gaps.observed_values
    out = np.where(segmented, inliers, -1)
    floor = _noise_floor(values, weights)
    unlabeled, too_short = np.zeros(len(out), dtype=bool), np.zeros(len(out), dtype=bool)
    for segment, basis in zip(segments, bases):
        members = segmented & (inliers == segment)
        short = ~segmented & (given == segment)
        if not short.any():
            continue
        energy, dof = observed_fit(values[members], weights[members], [basis])
        told = dof[:, 0] > 0
        noise = segment_noise(energy[:, 0], dof[:, 0]) if told.any() else np.nan
        # In-sample residuals: the subspace (n_features x dim numbers) was
        # fitted to these tracks' observed entries, which takes that many
        # degrees of freedom from their residuals on top of each track's
        # own dim coefficients.
        free = float(dof[told, 0].sum())
        noise = max(noise * free / max(free - basis.size, 1.0), floor)
        worst = 0.0
        if told.any() and noise > 0:
            worst = float(np.max(energy[told, 0] / noise / dof[told, 0]))
        energy, dof = observed_fit(values[short], weights[short], [basis])
        labels, short_of_dof = label_on_observed(energy, dof, [noise], floor=floor, per_dof=[worst])
        out[short] = np.where(labels == 0, segment, -1)
        unlabeled[short], too_short[short] = labels < 0, short_of_dof
    _warn_unlabeled(unlabeled[~segmented], too_short[~segmented], len(out), _largest_dim(bases))
    return out
