"""The articulated segmenter, one idea per module.

- ``_neighbors``: image neighbors of the trajectories, principal coordinates;
- ``_residuals``: residual affinity of local motion models (dense and sparse);
- ``_graphs``: the dense and sparse paths behind one interface;
- ``_outliers``: the outlier test;
- ``_k_subspaces``: k-subspaces with reseeding of starved segments;
- ``_ensemble``: the ensemble of neighborhoods and its threads;
- ``_estimator``: :class:`ArticulatedMotionClustering`.
"""

from ...subspace import leave_one_out_residuals
from ._estimator import ArticulatedMotionClustering
from ._k_subspaces import k_subspaces, total_residual

__all__ = ["ArticulatedMotionClustering", "k_subspaces", "leave_one_out_residuals", "total_residual"]
