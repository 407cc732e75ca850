"""Residual affinity: how well each trajectory fits the local motion model of another."""

import numpy as np

from ...subspace import gram_basis, residuals_to_subspace
from ...utils import CACHE_BLOCK_ENTRIES, RESIDUAL_ROUNDING, blocks


def neighborhood_bases(X, neighborhoods, dim):
    """Orthonormal basis of the ``dim`` leading right singular vectors of each neighborhood.

    ``X[neighborhoods[i]]`` is a few rows by many columns, whose small Gram
    matrix gives the basis (:func:`~skchain.subspace.gram_basis`, with zero
    columns for directions that are rounding error).

    Returns
    -------
    bases : ndarray of shape (n, n_features, dim)
    """
    n_rows, size = neighborhoods.shape
    dim = min(dim, size)
    bases = np.empty((n_rows, X.shape[1], dim))
    for rows in blocks(n_rows, size * X.shape[1]):
        bases[rows] = gram_basis(X[neighborhoods[rows]], dim)
    return bases


def _squared_norms(residuals):
    """Squared norm of each residual vector (the last axis)."""
    return np.einsum("...f,...f->...", residuals, residuals)


# A squared residual below this fraction of its row's squared norm is
# recomputed from the residual itself: the difference of squared norms
# keeps an error of about 1e-11 of the norm (measured on the person), so
# above this it is exact to 1e-5, far below any effect on an affinity,
# and below it (noise-free tracks in their own part's model) it is rounding.
_CANCELLATION = 1e-6

# Above this share of cancelled pairs in a block of models, the whole block
# takes explicit residuals (break-even measured near a quarter).
_EXPLICIT_SHARE = 0.25


def squared_residuals_to_models(X, bases, sq_norms):
    """``r2[i, j]``: squared distance of row ``j`` of ``X`` to the span of ``bases[i]``.

    ``||x||**2 - ||B.T x||**2`` for every pair, a tenth of the cost of
    forming every residual (``n x n x n_features``); the pairs where the
    difference cancels (``_CANCELLATION``) take the explicit residual,
    :func:`~skchain.subspace.residuals_to_subspace`.

    Parameters
    ----------
    X : ndarray of shape (n_samples, n_features)
    bases : ndarray of shape (n_models, n_features, dim)
        Orthonormal columns (zero columns allowed).
    sq_norms : ndarray of shape (n_samples,)
        The rows' squared norms.

    Returns
    -------
    r2 : ndarray of shape (n_models, n_samples)
    """
    r2 = np.empty((len(bases), len(X)))
    for models in blocks(len(bases), X.shape[0] * bases.shape[2], max_entries=CACHE_BLOCK_ENTRIES):
        block_bases = bases[models]
        block = sq_norms - _squared_norms(np.matmul(X, block_bases))
        cancelled = block < _CANCELLATION * sq_norms
        if cancelled.mean() > _EXPLICIT_SHARE:
            # Most pairs cancel (noise-free tracks, a few large parts):
            # every residual of the block, formed whole, costs less than
            # gathering the pairs one by one.
            for sub in blocks(len(block_bases), X.size, max_entries=CACHE_BLOCK_ENTRIES):
                block[sub] = _squared_norms(residuals_to_subspace(X, block_bases[sub]))
        else:
            pair_models, pair_rows = np.nonzero(cancelled)
            for pairs in blocks(
                len(pair_models), bases.shape[1] * bases.shape[2], max_entries=CACHE_BLOCK_ENTRIES
            ):
                basis = block_bases[pair_models[pairs]]
                row = X[pair_rows[pairs], None, :]
                block[pair_models[pairs], pair_rows[pairs]] = _squared_norms(
                    residuals_to_subspace(row, basis)
                )[:, 0]
        r2[models] = block
    return r2


def residual_affinity(X, order, n_neighbors, dim, scale):
    """Affinity from how well each trajectory fits the other's local motion model.

    Every trajectory gets a ``dim``-dimensional subspace fitted to it and its
    ``n_neighbors`` nearest trajectories *in the image*; ``r[i, j]`` is the
    distance of trajectory ``j`` to the model of ``i``. The affinity is
    ``exp(-(r[i, j]**2 + r[j, i]**2) / (2 * scale**2 * sigma**2))`` with
    ``sigma**2`` the median squared residual of trajectories to their own
    neighborhoods' models: an inlier scale measured on the data.
    ``order`` lists every row's trajectories by image distance
    (:func:`~._neighbors.image_order`).
    """
    bases = neighborhood_bases(X, order[:, : n_neighbors + 1], dim)
    sq_norms = _squared_norms(X)
    r2 = squared_residuals_to_models(X, bases, sq_norms)
    own = np.take_along_axis(r2, order[:, 1 : n_neighbors + 1], axis=1)
    sigma2 = inlier_scale(own, sq_norms)
    affinity = np.exp(-(r2 + r2.T) / (2.0 * scale**2 * sigma2))
    np.fill_diagonal(affinity, 1.0)
    return affinity


def candidate_residuals(X, order, n_neighbors, dim, outside):
    """The sparse path's residuals: each row against its candidates only.

    ``order[:, 1:]`` are each row's candidates (its nearest trajectories in
    the image, :func:`~._neighbors.image_neighbors`). Returns ``r2[i, c] =
    r_ij**2 + r_ji**2`` for ``j = order[i, c + 1]``, both directions of
    :func:`residual_affinity`'s residuals, and its ``sigma**2``.
    ``X`` are principal coordinates, ``outside`` each row's squared norm
    beyond them (:func:`~._neighbors.principal_coordinates`), added to its
    residuals. ``O(n * n_candidates * dim * n_features)`` time, no
    ``n x n`` array.
    """
    n_samples, n_features = X.shape
    candidates = order[:, 1:]
    bases = neighborhood_bases(X, order[:, : n_neighbors + 1], dim)
    forward = np.empty(candidates.shape)
    backward = np.empty(candidates.shape)
    for rows in blocks(n_samples, candidates.shape[1] * n_features, max_entries=CACHE_BLOCK_ENTRIES):
        # Candidate j in the model of row i: (b, C, n_features) residuals.
        forward[rows] = _squared_norms(residuals_to_subspace(X[candidates[rows]], bases[rows]))
    for rows in blocks(n_samples, candidates.shape[1] * dim * n_features, max_entries=CACHE_BLOCK_ENTRIES):
        # Row i in the model of candidate j: (b, C, 1, n_features) residuals.
        residuals = residuals_to_subspace(X[rows, None, None, :], bases[candidates[rows]])
        backward[rows] = _squared_norms(residuals)[:, :, 0]
    forward += outside[candidates]
    backward += outside[:, None]
    sigma2 = inlier_scale(forward[:, :n_neighbors], _squared_norms(X) + outside)
    return forward + backward, sigma2


def inlier_scale(own, sq_norms):
    """Median squared residual of the rows to their own neighborhoods' models."""
    # Noise-free data leave rounding errors as residuals; measured against
    # those, every genuine fit would look like an outlier.
    rounding = RESIDUAL_ROUNDING**2 * float(np.mean(sq_norms))
    sigma2 = max(float(np.median(own)), rounding)
    if sigma2 == 0:
        raise ValueError(
            "Every trajectory is zero in every frame: there is no motion to "
            "segment. Check that X holds image coordinates."
        )
    return sigma2
