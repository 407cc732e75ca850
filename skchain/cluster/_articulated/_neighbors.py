"""Image neighbors of the trajectories, and the principal coordinates of the sparse path."""

import numpy as np

from ...subspace import gram_basis, rank_from_singular_values, residuals_to_subspace
from .._sparse_graph import nearest_rows, self_first


def mean_image_distances(X):
    """Mean image distance between every pair of trajectories, over the frames."""
    points = X.reshape(X.shape[0], -1, 2)
    n = X.shape[0]
    distances = np.zeros((n, n))
    dx, dy = np.empty((n, n)), np.empty((n, n))
    # Frame by frame keeps the memory at n^2 instead of n^2 * n_frames; the
    # in-place square root of the squares runs several times faster than
    # np.hypot and allocates nothing per frame.
    for frame in range(points.shape[1]):
        x, y = points[:, frame, 0], points[:, frame, 1]
        np.subtract.outer(x, x, out=dx)
        np.subtract.outer(y, y, out=dy)
        np.multiply(dx, dx, out=dx)
        np.multiply(dy, dy, out=dy)
        dx += dy
        distances += np.sqrt(dx, out=dx)
    return distances / points.shape[1]


def image_order(image_distances):
    """Every row's trajectories by image distance, nearest first, itself in column 0."""
    return self_first(np.argsort(image_distances, axis=1, kind="stable"))


def image_neighbors(X, n_neighbors, *, n_jobs=None):
    """Each trajectory's ``n_neighbors`` nearest trajectories in the image, itself first.

    The sparse path's stand-in for :func:`image_order`: distance is the
    root mean square over frames (Euclidean distance of rows over
    ``sqrt(n_frames)``), measured on the rows' leading principal
    coordinates, those above the noise's singular values
    (Gavish-Donoho): the rest is noise, nearly the same for every pair,
    and a tree search in the few dimensions left prunes well.

    Returns
    -------
    order : ndarray of shape (n_samples, n_neighbors + 1)
    """
    centered = X - X.mean(axis=0)
    # Principal axes from the small Gram matrix: one product, no n x n; its
    # eigenvalues give the rank, so gram_basis (which returns none) does not serve.
    variances, axes = np.linalg.eigh(centered.T @ centered)
    singular_values = np.sqrt(np.maximum(variances[::-1], 0.0))
    rank = rank_from_singular_values(singular_values, X.shape, method="noise")
    coords = centered @ axes[:, ::-1][:, : max(rank, 3)]
    n_neighbors = min(n_neighbors, X.shape[0] - 1)
    return self_first(nearest_rows(coords, n_neighbors + 1, tree=True, n_jobs=n_jobs))


def inlier_neighbors(order, inliers, width):
    """The inliers' neighbor lists without the outliers, renumbered; None if some get too short.

    Outliers are few, so dropping them from the lists keeps most of each
    and spares a second search. A list that loses more than a fifth of its
    entries (outliers bunched together) asks for a new search instead.
    """
    kept = order[inliers]
    is_inlier = inliers[kept]
    n_kept = int(is_inlier.sum(axis=1).min())
    if n_kept < max(2, int(0.8 * width)) + 1:
        return None
    # Inlier entries first, each row in its original (distance) order.
    moved = np.argsort(~is_inlier, axis=1, kind="stable")[:, :n_kept]
    renumber = np.cumsum(inliers) - 1
    return renumber[np.take_along_axis(kept, moved, axis=1)]


def principal_coordinates(X, rank):
    """Coordinates of the rows on the ``rank`` leading right singular vectors of ``X``.

    The sparse path works in this space: every part's motion subspace lies
    in the span of ``X``'s leading directions (at most 4 per part), and the
    rest is noise, so fits and residuals cost ``rank`` instead of
    ``n_features`` per row. Returns the coordinates and each row's squared
    norm outside them, which residuals add back.
    """
    axes = gram_basis(X, min(rank, X.shape[1]))
    outside = residuals_to_subspace(X, axes)
    return X @ axes, np.einsum("ij,ij->i", outside, outside)
