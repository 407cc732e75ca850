"""Trajectories with unobserved frames (``NaN``): masks and completion."""

from ._assign import observed_coefficients, observed_residuals
from ._distances import gappy_distances
from ._gappy import GappyTrajectories, read_gaps
from ._local import complete_locally, overlap_distances
from ._mask import ARTICULATED_SHARE, FITTED_SHARE, SEGMENTED_SHARE, observed_frames, segmented_tracks
from ._parts import complete_by_parts, fit_observed_subspace, observed_dimension, observed_total_residual
from ._short import keep_fitting_short_tracks, label_short_tracks

__all__ = [
    "ARTICULATED_SHARE",
    "FITTED_SHARE",
    "SEGMENTED_SHARE",
    "GappyTrajectories",
    "complete_by_parts",
    "complete_locally",
    "fit_observed_subspace",
    "label_short_tracks",
    "observed_frames",
    "overlap_distances",
    "read_gaps",
    "segmented_tracks",
]
