"""Leave-one-out residuals of a segment, exactly, by the secular equation of a rank-one downdate."""

import numpy as np

# Segments larger than this skip the leave-one-out residual (its users take
# the plain one): one row among so many cannot turn a direction of the fit
# towards itself, and the exact downdate costs O(rows * features * dim) per
# bisection step.
LOO_MAX_ROWS = 200

# The residuals come from a difference of squared norms, ||x||^2 minus what
# the fit of the others projects: below about sqrt(eps) of a row's norm they
# are rounding (measured up to 9e-8 of it on exact rows), where the plain
# residual is accurate to eps. Smaller ones are none.
LOO_ROUNDING = 1e-6

# A row's share of a direction below this fraction of its energy is none
# (that direction is deflated); bisection steps per root of the secular
# equation (each halves the bracket).
_DEFLATE = 1e-28
_BISECTIONS = 64
# Steps after which the bisection checks whether its brackets stopped moving.
_SETTLED_FROM = 48


def leave_one_out_residuals(rows, dim, *, return_basis=False):
    """Distance of each row to the subspace fitted to all the other rows.

    A wrong member otherwise hides: a least-squares fit turns one of its
    directions towards it, and its plain residual is small.

    Exact, without refitting: with ``rows = U S V^T``, removing row ``i``
    leaves the Gram matrix ``V (S^2 - a a^T) V^T``, ``a = S u_i``, a
    rank-one downdate of a diagonal. Its eigenvalues ``mu`` solve the
    secular equation ``1 = sum_k a_k^2 / (s_k^2 - mu)``, one root between
    each pair of consecutive ``s_k^2`` (found by bisection), and row ``i``'s
    squared projection on the eigenvector of a root is
    ``1 / sum_k a_k^2 / (s_k^2 - mu)^2``; its residual is what the ``dim``
    largest eigenvalues' eigenvectors leave. Directions the row has nothing
    in keep their ``s_k^2`` as eigenvalues, with nothing of the row.

    With ``return_basis``, also the ``dim``-dimensional basis fitted to all
    the rows (that of :func:`~skchain.subspace.subspace_basis`), from the
    same singular value decomposition.
    """
    U, s, vt = np.linalg.svd(rows, full_matrices=False)
    basis = vt[:dim].T
    poles = s**2  # descending
    weights = (U * s) ** 2  # a_k^2, one row per row
    totals = weights.sum(axis=1)  # squared norm of each row
    live = weights > _DEFLATE * totals[:, None]
    weights = np.where(live, weights, 0.0)
    # Each row's live poles first, in descending order; the j-th largest
    # root lies between the j-th and (j + 1)-th of them, the last one
    # below the smallest by at most the row's energy.
    order = np.argsort(~live, axis=1, kind="stable")
    sorted_poles = poles[order]
    n_live = live.sum(axis=1)
    # The other rows span at most len(rows) - 1 dimensions.
    dim = min(dim, len(rows) - 1, poles.size)
    n_roots = dim
    j = np.arange(n_roots)
    smallest = sorted_poles[np.arange(len(rows)), np.maximum(n_live - 1, 0)]
    hi = sorted_poles[:, :n_roots].copy()
    below = np.concatenate([sorted_poles[:, 1:], np.zeros((len(rows), 1))], axis=1)[:, :n_roots]
    lo = np.where(j[None, :] + 1 < n_live[:, None], below, (smallest - totals)[:, None])
    valid = j[None, :] < n_live[:, None]
    # The bisection's arrays are small (rows x roots x poles) and stepped 64
    # times, so its cost is the number of NumPy calls and allocations: the
    # buffers are made once, and the terms of deflated poles stay the zeros
    # they start as.
    shape = (len(rows), n_roots, poles.size)
    numerators = np.broadcast_to(weights[:, None, :], shape)
    counted = np.broadcast_to(weights[:, None, :] > 0, shape)
    gap, terms = np.empty(shape), np.zeros(shape)
    # Once a bracket has shrunk to adjacent floats its midpoint can round
    # onto the pole that bounds it: the term is then +inf, the limit from
    # inside the bracket, and the step moves the right end (a two-object
    # scene's segment of 33 rows did this; its residuals equal the explicit
    # leave-one-out ones to 1e-9).
    with np.errstate(divide="ignore"):
        for step in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            np.subtract(poles[None, None, :], mid[:, :, None], out=gap)
            np.divide(numerators, gap, out=terms, where=counted)
            # The secular function decreases across each bracket.
            above = 1.0 - terms.sum(axis=2) > 0
            # A step that moves no end leaves every later step the same: the
            # brackets have shrunk to adjacent floats (after 53-54 steps on
            # pixel data), and stopping there changes no digit.
            if step >= _SETTLED_FROM and not np.where(above, mid != lo, mid != hi).any():
                break
            np.copyto(lo, mid, where=above)
            np.copyto(hi, mid, where=~above)
        mu = 0.5 * (lo + hi)
        np.subtract(poles[None, None, :], mu[:, :, None], out=gap)
        # A root on its pole: infinite slope, so the row's share of it is 0,
        # the limit (a weight that small leaves the root within a float).
        slope = np.divide(numerators, gap**2, out=np.zeros(shape), where=counted).sum(axis=2)
    shares = np.where(valid, 1.0 / np.maximum(slope, np.finfo(float).tiny), 0.0)
    # The dim largest eigenvalues: the roots and the deflated poles (which
    # hold nothing of the row) compete.
    values = np.concatenate([np.where(valid, mu, -np.inf), np.where(~live, poles[None, :], -np.inf)], axis=1)
    shares = np.concatenate([shares, np.zeros_like(weights)], axis=1)
    top = np.argsort(-values, axis=1, kind="stable")[:, :dim]
    projected = np.take_along_axis(shares, top, axis=1).sum(axis=1)
    residuals = np.sqrt(np.maximum(totals - projected, 0.0))
    return (residuals, basis) if return_basis else residuals
