"""Pictures of segmentations, proximity tables and chains (needs matplotlib)."""

from ._plots import plot_chain, plot_proximity, plot_trajectories

__all__ = ["plot_chain", "plot_proximity", "plot_trajectories"]
