"""Geometry of linear subspaces: principal angles, bases, ranks, distances.

Every stage of skchain reuses these: the local subspaces of the
segmentation, the motion subspaces of the parts and their intersections.
"""

from ._affinity import projector_features, subspace_affinity
from ._angles import principal_angles
from ._basis import orthonormalize, subspace_basis
from ._distance import distance_to_subspace, distances_to_subspaces
from ._rank import estimate_rank, motion_dimension

__all__ = [
    "distance_to_subspace",
    "distances_to_subspaces",
    "estimate_rank",
    "motion_dimension",
    "orthonormalize",
    "principal_angles",
    "projector_features",
    "subspace_affinity",
    "subspace_basis",
]
