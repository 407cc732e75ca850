"""skchain: kinematic chains of articulated objects from 2-D feature trajectories.

Trajectories are rows of ``X`` with shape ``(n_trajectories, 2 * n_frames)``,
columns ``x_1, y_1, x_2, y_2, ...``.
"""

from .cluster import LocalSubspaceClustering

__version__ = "0.1.0"

__all__ = ["LocalSubspaceClustering", "__version__"]
