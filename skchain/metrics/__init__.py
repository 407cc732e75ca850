"""Scores for segmentations, outliers and chains, independent of how parts are numbered.

Every function takes true and predicted labels (and chains) and works with
:func:`sklearn.metrics.make_scorer`; :func:`make_chain_scorer` builds the
scorer of a chain, which is not a per-row prediction.
"""

from ._chains import chain_f1, chain_scores, make_chain_scorer
from ._outliers import outlier_precision, outlier_precision_recall, outlier_recall
from ._segmentation import match_labels, segmentation_accuracy, segmentation_error

__all__ = [
    "chain_f1",
    "chain_scores",
    "make_chain_scorer",
    "match_labels",
    "outlier_precision",
    "outlier_precision_recall",
    "outlier_recall",
    "segmentation_accuracy",
    "segmentation_error",
]
