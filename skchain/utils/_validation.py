"""Input checks shared by the estimators that read X as trajectories."""

import numpy as np
from sklearn.utils.validation import validate_data


def validate_trajectories(estimator, X, *, reset=True):
    """``validate_data`` for trajectories: float64, 2-D, an (x, y) pair per frame.

    Parameters
    ----------
    estimator : estimator
        The estimator being fitted (or predicting, with ``reset=False``).
    X : array-like of shape (n_trajectories, 2 * n_frames)
    reset : bool, default=True
        Whether to record ``n_features_in_`` (fit) or check it (predict).

    Returns
    -------
    X : ndarray of shape (n_trajectories, 2 * n_frames), dtype float64

    Raises
    ------
    ValueError
        If ``X`` is not a finite 2-D array of at least 2 rows, or has an odd
        number of columns.
    """
    X = validate_data(
        estimator, X, dtype=[np.float64, np.float32], ensure_min_samples=2, reset=reset
    )
    check_even_columns(X)
    return X.astype(np.float64, copy=False)


def check_even_columns(X, *, what="X", hint=""):
    """Trajectories need an (x, y) pair of columns per frame."""
    if X.shape[1] % 2:
        raise ValueError(
            f"{what} has {X.shape[1]} columns; trajectories need an x and a y per "
            f"frame (columns x_1, y_1, x_2, y_2, ...), so an even number.{hint}"
        )


def check_n_clusters(n_clusters, n_samples):
    """A clusterer cannot make more clusters than it has samples."""
    if n_clusters > n_samples:
        raise ValueError(
            f"n_clusters={n_clusters} exceeds the number of samples "
            f"({n_samples}); lower n_clusters or pass more trajectories."
        )
