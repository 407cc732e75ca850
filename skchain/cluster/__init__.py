"""Segmentation of trajectories into motions."""

from ._local_subspace import LocalSubspaceClustering

__all__ = ["LocalSubspaceClustering"]
