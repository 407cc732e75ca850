"""Segmentation of trajectories into motions."""

from ._articulated import ArticulatedMotionClustering
from ._local_subspace import LocalSubspaceClustering

__all__ = ["ArticulatedMotionClustering", "LocalSubspaceClustering"]
