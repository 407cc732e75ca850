"""Image neighbors of the trajectories, and the principal coordinates of the sparse path."""

import numpy as np

from ...subspace import gram_basis, rank_from_singular_values, residuals_to_subspace
from .._sparse_graph import nearest_rows, self_first

# Rows of the distance matrix computed per block: a block's buffers (three
# arrays of _DISTANCE_BLOCK x n_samples) stay in cache across the frames.
_DISTANCE_BLOCK = 64


def mean_image_distances(X):
    """Mean image distance between every pair of trajectories, over the frames.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.cluster._articulated._neighbors import mean_image_distances
    >>> X = np.array([[0.0, 0.0, 0.0, 0.0], [3.0, 4.0, 0.0, 1.0]])
    >>> mean_image_distances(X)
    array([[0., 3.],
           [3., 0.]])
    """
    points = X.reshape(X.shape[0], -1, 2)
    n, n_frames = points.shape[:2]
    xs = np.ascontiguousarray(points[:, :, 0].T)
    ys = np.ascontiguousarray(points[:, :, 1].T)
    distances = np.empty((n, n))
    width = min(_DISTANCE_BLOCK, n)
    buffers = [np.empty(width * n) for _ in range(3)]
    # One block of rows at a time, against the columns from its first row
    # on (the matrix is symmetric, and (a - b)**2 == (b - a)**2 exactly),
    # frame by frame: the memory stays at n^2, the block's buffers in
    # cache, and the in-place square root of the squares runs several times
    # faster than np.hypot and allocates nothing per frame.
    for start in range(0, n, width):
        stop = min(start + width, n)
        shape = (stop - start, n - start)
        dx, dy, total = (buffer[: shape[0] * shape[1]].reshape(shape) for buffer in buffers)
        total[...] = 0.0
        for frame in range(n_frames):
            x, y = xs[frame], ys[frame]
            np.subtract.outer(x[start:stop], x[start:], out=dx)
            np.subtract.outer(y[start:stop], y[start:], out=dy)
            np.multiply(dx, dx, out=dx)
            np.multiply(dy, dy, out=dy)
            dx += dy
            total += np.sqrt(dx, out=dx)
        distances[start:stop, start:] = total
        distances[start:, start:stop] = total.T
    distances /= n_frames
    return distances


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
