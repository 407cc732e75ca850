"""Geometry of linear subspaces: principal angles, bases, ranks, distances.

Every stage of skchain reuses these: the local subspaces of the
segmentation, the motion subspaces of the parts and their intersections.
"""

from ._affine import AffineHull, affine_hull
from ._affinity import candidate_affinity, projector_features, subspace_affinity
from ._angles import principal_angles
from ._basis import gram_basis, orthonormalize, subspace_basis
from ._distance import (
    distance_to_subspace,
    distances_to_subspaces,
    nearest_subspace,
    nearest_within,
    residuals_to_subspace,
)
from ._leave_one_out import LOO_MAX_ROWS, LOO_ROUNDING, leave_one_out_residuals
from ._rank import (
    MAX_MOTION_DIM,
    RANK_METHODS,
    RIGID_DIM,
    SegmentSizes,
    estimate_rank,
    motion_dimension,
    rank_from_singular_values,
    too_small_for_subspace,
)

# Public API: the names below. The rest imported above are shared with the
# other subpackages (which import them from here, never from the private
# modules) and are not part of it.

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
