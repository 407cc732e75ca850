"""Many small weighted least-squares problems at once, one per row (or per column).

Fitting a subspace to observed entries only gives every row its own
``dim x dim`` Gram matrix, ``sum_f weights[n, f] * outer(basis[f], basis[f])``,
with ``dim`` between 1 and about 10 and thousands of rows. LAPACK's batched
``inv`` and ``solve`` handle such stacks one matrix per call, and at these
sizes the calls cost more than the arithmetic. Here the batch is the last
axis instead, ``(dim, dim, n)``, and Gauss-Jordan elimination runs one pivot
at a time over all ``n`` matrices with contiguous vector operations: 2-5x
faster than ``np.linalg.inv`` on stacks of a few thousand 4-7 dimensional
matrices, to rounding.

The matrices are symmetric positive definite once ridged (:func:`ridged`),
so elimination without pivoting is stable: every pivot is a Schur complement
of an SPD matrix, hence positive.
"""

import numpy as np

# Relative ridge of every solve and inverse: a Gram matrix that is singular
# (a row seen in fewer coordinates than the subspace has dimensions, exact
# data with no noise to regularize the prior) stays invertible, and the
# ridge is far below any value the data determine.
RIDGE = 1e-10


def weighted_grams(weights, vectors):
    """``sum_f weights[n, f] * outer(vectors[f], vectors[f])`` for every ``n``, batch last.

    One matrix product with the vectors' outer products, ``(d^2 x f)`` times
    ``(f x n)``, instead of a three-operand einsum, which loops in C
    without BLAS.

    Parameters
    ----------
    weights : ndarray of shape (n, n_features)
    vectors : ndarray of shape (n_features, dim)

    Returns
    -------
    grams : ndarray of shape (dim, dim, n)
    """
    dim = vectors.shape[1]
    outer = (vectors[:, :, None] * vectors[:, None, :]).reshape(len(vectors), dim * dim)
    return (outer.T @ weights.T).reshape(dim, dim, len(weights))


def ridged(grams):
    """``grams`` (batch last) plus a ridge relative to each one's trace."""
    dim = grams.shape[0]
    diagonal = np.arange(dim)
    ridge = RIDGE * np.trace(grams) + np.finfo(float).tiny
    out = grams.copy()
    out[diagonal, diagonal] += ridge
    return out


def spd_inverse(grams):
    """Inverses of symmetric positive definite matrices stacked batch last, ``(dim, dim, n)``.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing._batched import spd_inverse
    >>> rng = np.random.default_rng(0)
    >>> factors = rng.normal(size=(6, 3, 3))
    >>> grams = factors @ factors.transpose(0, 2, 1) + np.eye(3)
    >>> inverse = spd_inverse(grams.transpose(1, 2, 0)).transpose(2, 0, 1)
    >>> bool(np.allclose(inverse @ grams, np.eye(3)))
    True
    """
    inverse = np.array(grams, dtype=float)
    for k in range(inverse.shape[0]):
        pivot = 1.0 / inverse[k, k]
        row = inverse[k] * pivot
        column = inverse[:, k].copy()
        inverse -= column[:, None] * row[None]
        inverse[k] = row
        inverse[:, k] = -column * pivot
        inverse[k, k] = pivot
    return inverse


def ridged_solve(grams, targets):
    """Solutions of ``ridged(grams)[..., n] @ x[n] = targets[n]`` for every ``n``, and the inverses.

    Parameters
    ----------
    grams : ndarray of shape (dim, dim, n)
        Symmetric positive semi-definite, batch last.
    targets : ndarray of shape (n, dim)

    Returns
    -------
    solutions : ndarray of shape (n, dim)
    inverses : ndarray of shape (dim, dim, n)
        Of the ridged ``grams``.
    """
    inverses = spd_inverse(ridged(grams))
    # Batch last in the operands too: twice as fast as "ijn,nj->ni".
    return np.einsum("ijn,jn->in", inverses, np.ascontiguousarray(targets.T)).T, inverses
