"""Many sequences at once: one estimator per sequence, through joblib (or dask)."""

from ._many import fit_many

__all__ = ["fit_many"]
