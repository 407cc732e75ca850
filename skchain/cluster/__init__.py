"""Segmentation of trajectories into motions."""

from ._articulated import ArticulatedMotionClustering
from ._local_subspace import LocalSubspaceClustering
from ._n_clusters import eigengap_n_clusters, residual_n_clusters

__all__ = [
    "ArticulatedMotionClustering",
    "LocalSubspaceClustering",
    "eigengap_n_clusters",
    "residual_n_clusters",
]
