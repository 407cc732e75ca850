"""One fit of the chain for one fill of the gaps: parts, proximity graph, chains."""

from dataclasses import dataclass

import numpy as np
from networkx import Graph

from ._diagnostics import warn_degenerate_parts
from ._gaps import label_short_tracks_by_parts, refine_with_gaps
from ._hull_gap import hull_gap_matrix
from ._links import describe_links
from ._parts import drop_small_parts, fit_parts, part_dimension, part_members
from ._proximity import center_image, proximity_matrices
from ._segmentation import reject_outliers, segment
from ._trees import grow_chains, proximity_graph, split_rule


@dataclass(frozen=True, eq=False)
class ChainFit:
    """The fitted state of one fit, before the estimator keeps it.

    The fields are the estimator's fitted attributes of the same names
    (``segmenter_``, ...); ``parts`` holds each part's
    :class:`~skchain.chain._parts.Part`, keyed by label, ascending.
    """

    segmenter: object
    outlier_rejector: object
    image_origin: np.ndarray
    labels: np.ndarray
    segments: np.ndarray
    parts: dict
    proximity: np.ndarray
    second_proximity: np.ndarray
    hull_gaps: np.ndarray
    graph: Graph
    split_on: str
    threshold: float
    chains: list


def fit_chain(X, gaps, column, *, segmenter, rejector, subspace_dim, threshold, axis_cutoff, no_parts_fix):
    """The whole fit for one fill of the gaps, as a :class:`ChainFit`.

    Parameters
    ----------
    X : ndarray of shape (n_trajectories, 2 * n_frames)
        The trajectories, ``NaN`` where unobserved.
    gaps : GappyTrajectories
        Their gaps and first fill (:func:`~skchain.missing.read_gaps`).
    column : ndarray of shape (n_trajectories,) or None
        The precomputed segmentation, read when ``segmenter`` is None.
    segmenter, rejector : estimator or None
        Unfitted steps (:mod:`~skchain.chain._segmentation`).
    subspace_dim, threshold, axis_cutoff
        As the estimator's parameters.
    no_parts_fix : str
        What the user can do when no part is left, for the error.
    """
    labels, dims_of, centered, origin, located = segment_parts(
        X, gaps, column, segmenter, rejector, subspace_dim
    )
    labels = drop_small_parts(labels, dims_of)
    segments = np.unique(labels[labels >= 0])
    if segments.size == 0:
        raise ValueError(
            f"No part kept enough trajectories for a motion subspace; track more points or {no_parts_fix}."
        )
    parts = fit_parts(centered, labels, dims_of, gaps)
    labels = label_short_tracks_by_parts(gaps, labels, parts, origin)
    proximity, second = proximity_matrices([part.basis for part in parts.values()])
    members, dims = [part.members for part in parts.values()], [part.dim for part in parts.values()]
    hull_gaps = hull_gap_matrix(centered, members, dims, gaps.observed)
    graph = proximity_graph(
        proximity, second, hull_gaps, segments, [part.size for part in parts.values()], dims
    )
    split_on, threshold = split_rule(threshold)
    chains = grow_chains(graph, threshold, weight=split_on)
    warn_degenerate_parts(centered, parts, chains)
    describe_links(chains, parts, centered, located, None if gaps.complete else gaps.weights, axis_cutoff)
    return ChainFit(
        segmenter,
        rejector,
        origin,
        labels,
        segments,
        parts,
        proximity,
        second,
        hull_gaps,
        graph,
        split_on,
        threshold,
        chains,
    )


def segment_parts(X, gaps, column, segmenter, rejector, subspace_dim):
    """Labels after segmentation, outlier rejection and, with gaps, the parts' refills.

    Returns
    -------
    labels : ndarray of shape (n_trajectories,)
    dims_of : dict
        Subspace dimension of each part label.
    centered : ndarray of shape (n_trajectories, 2 * n_frames)
        The complete trajectories (gaps filled), centered.
    origin : ndarray of shape (2,)
        The image point moved to the origin (:func:`~skchain.chain.center_image`).
    located : ndarray of shape (n_trajectories, 2 * n_frames)
        The complete trajectories in image coordinates, where links are located.
    """
    labels = segment(segmenter, gaps, column)
    labels = reject_outliers(rejector, X, gaps.filled, gaps.kept, labels)
    centered, origin = center_image(gaps.filled)
    if gaps.complete:
        dims_of = {
            label: part_dimension(centered[rows], subspace_dim) for label, rows in part_members(labels)
        }
        located = X
    else:
        centered, labels, dims_of = refine_with_gaps(
            X, gaps, labels, centered, origin, segmenter, rejector, subspace_dim
        )
        located = centered + np.tile(origin, X.shape[1] // 2)
    return labels, dims_of, centered, origin, located
