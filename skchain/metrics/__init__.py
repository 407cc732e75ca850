"""Scores for segmentations, independent of how segments are numbered."""

from ._segmentation import match_labels, segmentation_error

__all__ = ["match_labels", "segmentation_error"]
