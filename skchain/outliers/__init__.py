"""Outlier rejection inside segments."""

from ._ransac import SubspaceRANSAC

__all__ = ["SubspaceRANSAC"]
