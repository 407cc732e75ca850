"""Helpers for tests and benchmarks."""

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin


class GivenLabels(ClusterMixin, BaseEstimator):
    """A 'segmenter' that returns the labels it was given.

    Passed as ``KinematicChainEstimator(segmenter=GivenLabels(truth))`` it
    measures the chain stage alone, on the true segmentation.
    """

    def __init__(self, labels=None):
        self.labels = labels

    def fit(self, X, y=None):
        self.labels_ = np.asarray(self.labels)
        return self
