"""Fit each part's motion subspace to its observed entries only, and fill the rest.

With the segmentation known, a part's trajectories (centered image
coordinates) are a low-rank matrix ``R ~ C B^T``: ``B`` the part's motion
subspace over all frames (2 * n_frames x dim), ``C`` one coefficient vector
per trajectory. Alternating least squares over the observed entries fits
both (Wiberg's and Buchanan & Fitzgibbon's "PowerFactorization" family).

Two rescues keep it well-posed where the data say little:

- a trajectory seen only while its part barely moves does not determine
  all its coefficients, so each coefficient vector is shrunk towards the
  part's typical one (a Gaussian prior fitted to the part's coefficients,
  weighted by the residual noise, as probabilistic PCA with missing data
  does): it becomes "a typical point of the part, consistent with what was
  seen";
- a frame seen in fewer trajectories of the part than its dimension does
  not determine the part's motion there, so that frame keeps the motion of
  the starting fill (the neighbors' completion).
"""

import numpy as np

from ..subspace import gram_basis
from ..utils import OBSERVED_ROUNDING
from ._assign import observed_fit
from ._batched import ridged, ridged_solve, weighted_grams

# Rounding floor of the residual noise, relative to the values' mean square:
# exact data have no noise, and a prior weighted by zero noise vanishes.
_NOISE_FLOOR = 1e-20


def fit_observed_subspace(rows, weights, start, dim, *, n_iter=30):
    """A ``dim``-dimensional subspace fitted to the observed entries of ``rows``.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        Values, anything where unobserved.
    weights : ndarray of shape (n_rows, n_features)
        1 where observed, 0 where not.
    start : ndarray of shape (n_rows, n_features)
        A complete first guess (observed entries equal to ``rows``).
    dim : int
        Subspace dimension.
    n_iter : int, default=30
        Alternations.

    Returns
    -------
    basis : ndarray of shape (n_features, dim)
        Orthonormal.
    completed : ndarray of shape (n_rows, n_features)
        ``rows`` where observed, the fitted model elsewhere.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing import fit_observed_subspace
    >>> rng = np.random.default_rng(0)
    >>> rows = rng.normal(size=(20, 2)) @ rng.normal(size=(2, 12))
    >>> weights = (rng.uniform(size=rows.shape) > 0.3).astype(float)
    >>> basis, completed = fit_observed_subspace(rows, weights, np.where(weights > 0, rows, 0), 2)
    >>> bool(np.allclose(completed, rows, atol=1e-6))
    True
    """
    dim = int(min(dim, *rows.shape))
    basis = _leading_directions(start, dim)
    values = np.where(weights > 0, rows, 0.0)
    weighted_values = weights * values
    n_observed = weights.sum()
    # Frames (features) seen by too few rows keep the starting fill's motion.
    determined = weights.sum(axis=0) > dim
    coefficients = start @ basis
    # The coefficients' spread about their mean: the prior's covariance. Each
    # round adds back what shrinking took away (the posterior covariance, as
    # EM does), or the prior would tighten round after round.
    uncertainty = np.zeros((dim, dim))
    noise_floor = _NOISE_FLOOR * float(np.sum(values**2)) / max(n_observed, 1.0)
    free = max(n_observed - dim * (rows.shape[0] + rows.shape[1]), 1.0)
    residual = np.empty_like(values)
    for _ in range(n_iter):
        np.matmul(coefficients, basis.T, out=residual)
        np.subtract(values, residual, out=residual)
        residual *= weights
        noise = max(np.sum(residual**2) / free, noise_floor)
        mean = coefficients.mean(axis=0)
        deviations = coefficients - mean
        spread = deviations.T @ deviations / len(rows) + uncertainty
        precision = noise * np.linalg.inv(ridged(spread[:, :, None])[:, :, 0])
        gram = weighted_grams(weights, basis) + precision[:, :, None]
        target = weighted_values @ basis + precision @ mean
        coefficients, inverses = ridged_solve(gram, target)
        uncertainty = noise * np.mean(inverses, axis=2)
        gram_b = weighted_grams(weights.T, coefficients)
        target_b = weighted_values.T @ coefficients
        basis = np.where(determined[:, None], ridged_solve(gram_b, target_b)[0], basis)
        # Re-orthonormalize, carrying the coefficients along.
        q, r = np.linalg.qr(basis)
        basis, coefficients = q, coefficients @ r.T
        uncertainty = r @ uncertainty @ r.T
    completed = np.where(weights > 0, rows, coefficients @ basis.T)
    return basis, completed


def observed_total_residual(rows, weights, labels, n_clusters, dim, *, n_iter=8, cache=None):
    """Residual energy of a segmentation on the observed entries alone.

    Each segment's ``dim``-dimensional subspace is fitted to its rows'
    observed entries (:func:`fit_observed_subspace`, ``n_iter``
    alternations from the fill in ``rows``), and each row's residual to it
    is measured on those entries (its coefficients refitted to them). A
    fill made from one segmentation's parts fits that segmentation better
    than any other, so segmentations of the same filled rows are compared
    on this instead. A segment of ``dim`` rows or fewer costs 0, as it
    does in :func:`~skchain.cluster._articulated._k_subspaces.total_residual`.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        Complete rows: observed values where ``weights`` is 1, a fill elsewhere.
    weights : ndarray of shape (n_rows, n_features)
        1 where observed, 0 where filled.
    labels : ndarray of shape (n_rows,)
        Segment of each row, in ``range(n_clusters)``.
    n_clusters, dim : int
    cache : dict, default=None
        Each segment's residual by its members, kept across calls on the
        same ``rows``: segmentations compared with one another share most
        of their segments (the five ensemble members of a 10-part person
        with gaps had 10-15 distinct segments of 50).

    Returns
    -------
    residual : float
    """
    total = 0.0
    for k in range(n_clusters):
        members = np.flatnonzero(labels == k)
        if members.size <= dim:
            continue
        key = members.tobytes()
        energy = None if cache is None else cache.get(key)
        if energy is None:
            part, seen = rows[members], weights[members]
            basis, _ = fit_observed_subspace(part, seen, part, dim, n_iter=n_iter)
            energy = float(observed_fit(part, seen, [basis])[0].sum())
            if cache is not None:
                cache[key] = energy
        total += energy
    return total


def _leading_directions(rows, dim):
    """An orthonormal basis of the span of the ``dim`` leading right singular vectors of ``rows``.

    Where the alternations start. From the smaller Gram matrix: for rows
    taller than wide, :func:`~skchain.subspace.gram_basis`; otherwise the
    ``dim`` leading eigenvectors of ``rows @ rows.T``, mapped onto the
    features and orthonormalized: half the cost of the SVD of a part's few
    hundred rows, which was a third of a whole fit. QR keeps the columns
    orthonormal where a direction has no energy (exact data of lower
    rank), where dividing by its singular value would not.
    """
    if rows.shape[0] > rows.shape[1]:
        return gram_basis(rows, dim)
    # NumPy's eigh, not SciPy's: the two link separate BLAS thread pools,
    # and switching between them in the alternations slowed NumPy's products.
    _, vectors = np.linalg.eigh(rows @ rows.T)
    return np.linalg.qr(rows.T @ vectors[:, : -dim - 1 : -1])[0]


def complete_by_parts(X, observed, labels, start, dims):
    """Fill each part's unobserved entries from its own motion subspace.

    Parameters
    ----------
    X : ndarray of shape (n_trajectories, 2 * n_frames)
        ``NaN`` where unobserved.
    observed : ndarray of bool, shape (n_trajectories, n_frames)
    labels : ndarray of shape (n_trajectories,)
        Part of each trajectory; -1 (outliers) keep ``start``.
    start : ndarray of shape (n_trajectories, 2 * n_frames)
        A complete first guess, such as :func:`complete_locally`'s.
    dims : dict
        Subspace dimension of each part label.

    Returns
    -------
    completed : ndarray of shape (n_trajectories, 2 * n_frames)

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.datasets import make_articulated
    >>> from skchain.missing import complete_by_parts, complete_locally
    >>> scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    >>> start = complete_locally(scene.X, scene.observed)
    >>> filled = complete_by_parts(scene.X, scene.observed, scene.labels, start,
    ...                            {k: 4 for k in range(5)})
    >>> truth = make_articulated("arm", random_state=0).X
    >>> bool(np.abs(filled - truth).max() < 1e-6 * scene.extent)
    True
    """
    weights = np.repeat(observed, 2, axis=1).astype(float)
    completed = start.copy()
    for label, dim in dims.items():
        rows = labels == label
        _, completed[rows] = fit_observed_subspace(X[rows], weights[rows], start[rows], dim)
    return completed


def observed_dimension(rows, weights, start, dimension, *, base_dim, random_state=0, fitted=None):
    """A part's motion dimension read from its observed entries.

    A rank test on filled-in rows is fooled both ways: fills that lie on a
    model have no noise, which lowers the noise floor the test measures,
    and errors of a first fill look like structure. So the part is fitted
    at ``base_dim`` (4, rigid), its fills are given noise of the residual's
    level (every entry at least ``OBSERVED_ROUNDING`` of the values' root
    mean square: exact tracks leave only the fit's precision), and
    ``dimension`` (for example
    :func:`~skchain.subspace.motion_dimension`) reads the result: structure
    beyond ``base_dim`` in the observed entries still shows, the fills'
    does not.

    Parameters
    ----------
    rows, weights, start : as in :func:`fit_observed_subspace`
    dimension : callable
        Maps complete rows to a dimension.
    base_dim : int
        Dimension of the first fit.
    random_state : int, default=0
        Seed of the noise put on the fills (the result is deterministic).
    fitted : tuple of ndarray, default=None
        ``fit_observed_subspace(rows, weights, start, base_dim)``'s basis
        and completion, when the caller has them already.

    Returns
    -------
    dim : int
    completed : ndarray of shape (n_rows, n_features)
        The fit at ``base_dim``, the part's refill when ``dim == base_dim``.
    """
    if fitted is None:
        fitted = fit_observed_subspace(rows, weights, start, base_dim)
    basis, completed = fitted
    observed = weights > 0
    residual = (completed - (completed @ basis) @ basis.T)[observed]
    dof = max(observed.sum() - base_dim * sum(rows.shape), 1)
    sigma = np.sqrt(np.sum(residual**2) / dof)
    # Exact tracks leave only the fit's own precision as residual, which is
    # not noise: noise of that level on the fills alone, and none where
    # observed, would read as structure. Below the floor every entry is
    # brought to it; real noise is far above it and is left as measured.
    floor = OBSERVED_ROUNDING * np.sqrt(np.mean(completed**2))
    scale = np.where(observed, np.sqrt(max(floor**2 - sigma**2, 0.0)), max(sigma, floor))
    rng = np.random.default_rng(random_state)
    noisy = completed + scale * rng.standard_normal(rows.shape)
    return int(dimension(noisy)), completed
