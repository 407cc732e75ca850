"""Trajectories with gaps: refill each part from its own subspace, then segment again."""

from functools import partial

import numpy as np

from ..missing import (
    GappyTrajectories,
    complete_by_parts,
    label_short_tracks,
    observed_dimension,
    observed_residuals,
)
from ..subspace import RIGID_DIM, subspace_basis, too_small_for_subspace
from ._parts import OUTLIER_RMS, part_dimension, part_members
from ._segmentation import fit_segmenter, reject_outliers


def refine_with_gaps(X, gaps, labels, centered, origin, segmenter, rejector, subspace_dim):
    """Labels and trajectories refined from the parts' own subspaces.

    The neighbors' first fill of the gaps (``gaps.filled``, centered:
    ``centered``) carries errors of several times the noise. Each part's
    subspace fitted to what was observed refills its gaps better
    (:func:`refill`); the segmentation and outlier rejection are then redone
    on the refilled tracks, refilled again with the new parts, and rejected
    tracks that fit a part where they were seen rejoin it (:func:`readmit`).
    A precomputed segmentation (``segmenter`` None) is refilled once.

    Returns
    -------
    centered : ndarray of shape (n_trajectories, 2 * n_frames)
        The refilled trajectories, centered.
    labels : ndarray of shape (n_trajectories,)
    dims_of : dict
        Subspace dimension of each part label.
    """
    offset = np.tile(origin, X.shape[1] // 2)
    values = X - offset
    start, (refilled, dims_of) = centered, refill(values, gaps, labels, centered, subspace_dim)
    if segmenter is None:
        return refilled, labels, dims_of
    labels = labels.copy()
    fitted = fit_segmenter(segmenter, refilled[gaps.kept] + offset, gaps.weights[gaps.kept])
    labels[gaps.kept] = fitted.labels_
    labels = reject_outliers(rejector, X, refilled + offset, gaps.kept, labels)
    refilled, dims_of = refill(values, gaps, labels, start, subspace_dim)
    return refilled, readmit(values, gaps, labels, refilled, dims_of), dims_of


def refill(values, gaps, labels, start, subspace_dim):
    """Each part's gaps filled from its subspace fitted to the observed entries.

    :func:`~skchain.missing.complete_by_parts` fills them; with
    ``subspace_dim="auto"`` each part's dimension is first read from its
    observed entries (:func:`~skchain.missing.observed_dimension`), whose
    rigid fit is already the refill of a rigid part, so only the other parts
    are fitted again.

    Returns
    -------
    refilled : ndarray of shape (n_trajectories, 2 * n_frames)
        ``start`` with each part's unobserved entries refilled.
    dims_of : dict
        Subspace dimension of each part label.
    """
    weights = gaps.weights
    dims_of, rigid_fills = {}, {}
    for label, members in part_members(labels):
        if subspace_dim != "auto":
            dims_of[label] = subspace_dim
            continue
        dims_of[label], fill = observed_dimension(
            values[members],
            weights[members],
            start[members],
            partial(part_dimension, subspace_dim="auto"),
            base_dim=RIGID_DIM,
        )
        if dims_of[label] == RIGID_DIM:
            rigid_fills[label] = members, fill
    to_fit = {label: dim for label, dim in dims_of.items() if label not in rigid_fills}
    refilled = complete_by_parts(values, gaps.observed, labels, start, to_fit)
    for members, fill in rigid_fills.values():
        refilled[members] = fill
    return refilled, dims_of


def readmit(values, gaps, labels, centered, dims_of):
    """Give back to their part the rejected tracks that fit it where they were seen.

    The rejector judged the tracks against the first round's segments,
    filled by the neighbors; a track segmented with the wrong part in the
    first round can look like an outlier although what was observed of it
    fits a part well. A rejected,
    long-enough track whose observed entries lie as close to a part's
    subspace (fitted to the refilled ``centered`` tracks) as the part's own
    tracks do, within ``OUTLIER_RMS`` times their root mean square, joins
    that part; the others stay outliers. Parts of no more tracks than
    their dimension take none.
    """
    rejected = np.flatnonzero(gaps.kept & (labels < 0))
    # A part of no more tracks than its dimension fits them exactly: it has
    # no subspace to judge by, nor a spread of its own to set the limit.
    sizes = too_small_for_subspace(labels, dims_of)
    small = set(sizes.segments[sizes.too_small].tolist())
    parts = [(label, members) for label, members in part_members(labels) if label not in small]
    if rejected.size == 0 or not parts:
        return labels
    weights = gaps.weights
    bases = [subspace_basis(centered[members], dims_of[label]) for label, members in parts]
    limits = []
    for (_, members), basis in zip(parts, bases):
        own = observed_residuals(values[members], weights[members], [basis])[:, 0]
        limits.append(OUTLIER_RMS * np.sqrt(np.mean(own**2)))
    residuals = observed_residuals(values[rejected], weights[rejected], bases)
    nearest = np.argmin(residuals, axis=1)
    fits = residuals[np.arange(rejected.size), nearest] <= np.asarray(limits)[nearest]
    labels = labels.copy()
    labels[rejected[fits]] = np.asarray([label for label, _ in parts])[nearest[fits]]
    return labels


def label_short_tracks_by_parts(gaps, labels, parts, origin):
    """Labels with the tracks not segmented joined to the part their observed frames fit.

    The rule of :func:`~skchain.missing.label_short_tracks`, with the
    parts' subspaces (``parts``, label to :class:`~skchain.chain._parts.Part`,
    in coordinates centered on ``origin``): a short track takes the label of
    the part it fits, or -1. It joins the labels only: the parts' subspaces
    and members stay those fitted to the tracks seen long enough.
    """
    if gaps.kept.all() or not parts:
        return labels
    segments = np.fromiter(parts, dtype=int)
    offset = np.tile(origin, gaps.filled.shape[1] // 2)
    centered = GappyTrajectories(gaps.observed, gaps.kept, gaps.filled - offset)
    kept = labels[gaps.kept]
    index = np.where(np.isin(kept, segments), np.searchsorted(segments, kept), -1)
    bases = [part.basis for part in parts.values()]
    found = label_short_tracks(centered, index, bases)
    labels = labels.copy()
    short = ~gaps.kept
    labels[short] = np.where(found[short] >= 0, segments[found[short]], -1)
    return labels
