"""Joint or axis: does the two parts' stacked motion keep a direction above the noise?"""

import numpy as np

from ..missing import fit_observed_subspace, observed_residuals
from ..subspace import residuals_to_subspace
from ..utils import AXIS_STATISTIC_NOISE_FLOOR

# Draws of the gappy test's noise reference (see axis_statistic), and the
# alternations of each of its fits: more rounds cost more and typed no
# more links right (see docs/benchmarks.rst).
_NULL_DRAWS = 3
_FIT_ROUNDS = 10


def axis_statistic(rows_a, rows_b, basis_a, basis_b, weights=None):
    """The singular value that tells a joint from an axis, in units of the noise's largest.

    Two parts of motion dimensions ``d_a`` and ``d_b`` linked by a joint
    share one direction, so their trajectories stacked span
    ``d_a + d_b - 1`` dimensions; linked by an axis they share two and span
    one fewer. Without noise, the stacked rows' ``(d_a + d_b - 1)``-th
    singular value ``s`` is zero for an axis and the strength of the
    joint's extra direction otherwise. With noise, an axis leaves only the
    noise there, and the largest singular value of an ``n x D`` Gaussian
    noise matrix sits at the bulk edge ``sigma * (sqrt(n) + sqrt(D))``
    (Marchenko-Pastur), with fluctuations of a few percent (Tracy-Widom).
    The statistic is ``s`` over that edge, with ``n`` and ``D`` less the
    ``d_a + d_b - 2`` directions of the axis model and ``sigma**2`` the
    residual variance of the two parts' own fits. About 1 or below for an
    axis, above for a joint whose extra direction the noise has not
    buried: a ratio of singular values, independent of the scene's scale.

    With gaps (``weights``), each part's fill follows its own fitted
    subspace, and where the two disagree the fills add a direction to the
    stacked rows that is not the joint's; so the energy of the extra
    direction is measured on the observed entries alone (the residual of
    the best rank ``d_a + d_b - 2`` fit less that of the best rank
    ``d_a + d_b - 1`` fit, by alternating least squares), and the noise's
    share of it by the same measurement on the axis model's fit plus
    Gaussian noise of variance ``sigma**2`` on the same entries (mean of
    ``_NULL_DRAWS`` draws from a fixed seed). The draws go row by row of
    ``[rows_a; rows_b]``, so swapping the two parts moves the statistic by
    the draws' spread (a few percent); callers that need it independent of
    the parts' numbering pass them in a fixed order, as the chain does
    (the order of their first tracks).

    No spectral test sees a direction below the BBP threshold
    ``sigma * (n * D) ** 0.25``; how often links are typed right is in
    :doc:`/benchmarks` (``benchmarks/link_type_bound.py``).

    Parameters
    ----------
    rows_a, rows_b : ndarray of shape (n_a, n_features), (n_b, n_features)
        The two parts' trajectories, in the coordinates of the bases; with
        ``weights``, complete (gaps filled in).
    basis_a, basis_b : ndarray of shape (n_features, d_a), (n_features, d_b)
        Orthonormal bases of their motion subspaces.
    weights : ndarray of shape (n_a + n_b, n_features), default=None
        1 where the stacked rows ``[rows_a; rows_b]`` were observed, 0
        where filled in; None when nothing was filled.

    Returns
    -------
    statistic : float
        ``inf`` when the stacked rows have no ``(d_a + d_b - 1)``-th
        direction to test (too few rows or frames).

    Raises
    ------
    ValueError
        If the rows and bases are over different numbers of columns, or
        ``weights`` is not the stacked rows' shape.

    Examples
    --------
    >>> from skchain.chain import axis_statistic, center_image
    >>> from skchain.datasets import make_articulated
    >>> from skchain.subspace import subspace_basis
    >>> scene = make_articulated("human", noise=0.5, random_state=0)
    >>> X, _ = center_image(scene.X)
    >>> def statistic(a, b):
    ...     rows = [X[scene.labels == k] for k in (a, b)]
    ...     return axis_statistic(*rows, *(subspace_basis(r, 4) for r in rows))
    >>> scene.chains[0].edges[0, 1]["type"], scene.chains[0].edges[2, 3]["type"]
    ('joint', 'axis')
    >>> bool(statistic(2, 3) < 1.05 < statistic(0, 1))
    True
    """
    n_features = rows_a.shape[1]
    if not (rows_b.shape[1] == basis_a.shape[0] == basis_b.shape[0] == n_features):
        raise ValueError(
            f"rows_a, rows_b, basis_a and basis_b must describe the same frames: got "
            f"{rows_a.shape[1]} and {rows_b.shape[1]} columns of rows, {basis_a.shape[0]} and "
            f"{basis_b.shape[0]} rows of bases."
        )
    if weights is not None and np.shape(weights) != (len(rows_a) + len(rows_b), n_features):
        raise ValueError(
            f"weights must mark the stacked rows [rows_a; rows_b], shape "
            f"{(len(rows_a) + len(rows_b), n_features)}, got {np.shape(weights)}."
        )
    k = basis_a.shape[1] + basis_b.shape[1] - 2  # the stacked rows' rank under an axis
    stacked = np.vstack([rows_a, rows_b])
    n_rows = len(stacked)
    if min(n_rows, n_features) <= k:
        return np.inf
    split = len(rows_a)
    parts = (
        (rows_a, basis_a, None if weights is None else weights[:split]),
        (rows_b, basis_b, None if weights is None else weights[split:]),
    )
    residual = sum(_residual_energy(rows, basis, w) for rows, basis, w in parts)
    # Degrees of freedom of the parts' residuals; filled entries are not data.
    free = sum(
        max(rows.shape[0] - basis.shape[1], 1) * (n_features - basis.shape[1])
        - (0 if w is None else float(np.sum(w == 0)))
        for rows, basis, w in parts
    )
    mean_square = float(np.sum(stacked**2)) / stacked.size
    sigma2 = max(residual / max(free, 1), AXIS_STATISTIC_NOISE_FLOOR * mean_square)
    if weights is None:
        energy = float(np.linalg.svd(stacked, compute_uv=False)[k] ** 2)
        noise = sigma2 * (np.sqrt(n_rows - k) + np.sqrt(n_features - k)) ** 2
    else:
        energy, basis, completed = _extra_energy(stacked, weights, k)
        noise = _null_energy((completed @ basis) @ basis.T, weights, k, sigma2)
    # Square roots first: a null energy near zero (a degenerate gappy fit)
    # must give a huge statistic, not an overflow.
    return float(np.sqrt(max(energy, 0.0)) / np.sqrt(max(noise, np.finfo(float).tiny)))


def _residual_energy(rows, basis, weights=None):
    """Squared residual of ``rows`` to ``basis``: every entry, or the observed ones."""
    if weights is None:
        return float(np.sum(residuals_to_subspace(rows, basis) ** 2))
    rms = observed_residuals(rows, weights, [basis])[:, 0]
    return float(np.sum(rms**2 * np.maximum(weights.sum(axis=1) - basis.shape[1], 1)))


def _observed_fit(rows, weights, dim):
    """Observed residual energy of the best ``dim``-dimensional fit, its basis and completion."""
    basis, completed = fit_observed_subspace(rows, weights, rows, dim, n_iter=_FIT_ROUNDS)
    return _residual_energy(rows, basis, weights), basis, completed


def _extra_energy(rows, weights, k):
    """Observed energy of the (k+1)-th direction of ``rows``, and their rank-k fit.

    The best rank-k fit's observed residual less the best rank-(k+1) fit's;
    returns it with the rank-k basis and completion.
    """
    residual_k, basis, completed = _observed_fit(rows, weights, k)
    return residual_k - _observed_fit(rows, weights, k + 1)[0], basis, completed


def _null_energy(model, weights, k, sigma2):
    """The (k+1)-th direction's observed energy when the rank-k ``model`` is the truth.

    The rank-k fit's residual less the rank-(k+1) fit's, on ``model`` plus
    Gaussian noise of variance ``sigma2`` where observed; the mean over
    ``_NULL_DRAWS`` draws from a fixed seed.
    """
    rng = np.random.default_rng(0)
    draws = []
    for _ in range(_NULL_DRAWS):
        noisy = model + np.sqrt(sigma2) * rng.normal(size=model.shape) * weights
        draws.append(_extra_energy(noisy, weights, k)[0])
    return float(np.mean(draws))


def sharing_cost(rows_a, rows_b, basis_a, basis_b, index, observed_shares=(1.0, 1.0)):
    """What sharing their ``index``-th principal direction costs two parts, in noise units.

    Asks whether the parts could share their ``index``-th principal
    direction: ``index=2``, a third one, as two parts with the same motion
    do and linked parts do not. Replacing the two ``index``-th principal
    vectors by their bisector moves each part's fit by ``sin(theta / 2)``,
    so the energy lost is ``(E_a + E_b) * sin(theta / 2)**2``, ``E`` the
    energy of each part's trajectories along its principal vector, measured
    in units of the noise energy of one direction, ``sigma**2 * (n_features
    - d)``, with ``sigma**2`` the residual variance of the two parts' fits.

    Returns
    -------
    statistic : float
        ``inf`` when a subspace has ``index`` dimensions or fewer.
    """
    if min(basis_a.shape[1], basis_b.shape[1]) <= index:
        return np.inf
    Y, cosines, Zt = np.linalg.svd(basis_a.T @ basis_b)
    theta = np.arccos(np.clip(cosines[index], -1.0, 1.0))
    energy = np.sum((rows_a @ (basis_a @ Y[:, index])) ** 2) + np.sum((rows_b @ (basis_b @ Zt[index])) ** 2)
    residual = np.sum(residuals_to_subspace(rows_a, basis_a) ** 2) + np.sum(
        residuals_to_subspace(rows_b, basis_b) ** 2
    )
    n_features = rows_a.shape[1]
    dim = max(basis_a.shape[1], basis_b.shape[1])
    n_entries = rows_a.size + rows_b.size
    # Degrees of freedom of the residuals of two rank-d fits.
    free = max(
        sum(
            max(rows.shape[0] - basis.shape[1], 0) * (n_features - basis.shape[1]) - (1 - share) * rows.size
            for rows, basis, share in zip((rows_a, rows_b), (basis_a, basis_b), observed_shares)
        ),
        1,
    )
    mean_square = (np.sum(rows_a**2) + np.sum(rows_b**2)) / n_entries
    # Tracks that never move leave no noise and no energy: sharing costs
    # nothing (0), not 0 / 0.
    sigma2 = max(residual / free, AXIS_STATISTIC_NOISE_FLOOR * mean_square, np.finfo(float).tiny)
    return float(energy * np.sin(theta / 2) ** 2 / (sigma2 * max(n_features - dim, 1)))
