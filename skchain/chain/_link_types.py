"""Joint or axis: does a second shared direction fit the data within noise?"""

import numpy as np

# Relative floor on the noise variance, so that noise-free data (residuals at
# rounding level) still give a finite, tiny statistic for a true axis.
_NOISE_FLOOR = 1e-10


def axis_statistic(rows_a, rows_b, basis_a, basis_b, observed_shares=(1.0, 1.0)):
    """Cost of making two linked parts share a second direction, in noise units.

    Two parts linked by a joint share one direction of their motion
    subspaces; linked by an axis, two. The second principal angle
    ``theta_2`` alone cannot tell them apart under noise: a hinge's second
    shared direction is the image of the hinge axis, along which a limb is
    usually thin, so noise tilts it by a large angle. What matters is what
    the tilt costs. Replacing the two second principal vectors by their
    bisector moves each part's fit by ``sin(theta_2 / 2)``, so the energy
    lost is ``(E_a + E_b) * sin(theta_2 / 2)**2``, ``E`` the energy of each
    part's trajectories along its principal vector. Measured in units of
    the noise energy of one direction, ``sigma**2 * (n_features - d)`` with
    ``sigma**2`` the residual variance of the two parts' own fits, the
    statistic is small for an axis (the tilt is noise) and large for a
    joint. It is a ratio of energies: independent of the scene's scale.

    Parameters
    ----------
    rows_a, rows_b : ndarray of shape (n_a, n_features), (n_b, n_features)
        The two parts' trajectories, in the coordinates of the bases.
    basis_a, basis_b : ndarray of shape (n_features, d_a), (n_features, d_b)
        Orthonormal bases of their motion subspaces.
    observed_shares : pair of float, default=(1.0, 1.0)
        Fraction of each part's entries that were observed rather than
        filled in (:mod:`skchain.missing`): filled entries lie on the fit,
        so only observed ones count as degrees of freedom of the noise.

    Returns
    -------
    statistic : float
        ``inf`` when a subspace has a single dimension (no second angle).
    """
    return sharing_cost(rows_a, rows_b, basis_a, basis_b, 1, observed_shares)


def sharing_cost(rows_a, rows_b, basis_a, basis_b, index, observed_shares=(1.0, 1.0)):
    """What sharing their ``index``-th principal direction costs two parts, in noise units.

    :func:`axis_statistic` is ``index=1`` (the second direction, shared by
    an axis); ``index=2`` asks whether the parts share a third one, as two
    parts with the same motion do and linked parts do not. See
    :func:`axis_statistic` for the formula.

    Returns
    -------
    statistic : float
        ``inf`` when a subspace has ``index`` dimensions or fewer.
    """
    if min(basis_a.shape[1], basis_b.shape[1]) <= index:
        return np.inf
    Y, cosines, Zt = np.linalg.svd(basis_a.T @ basis_b)
    theta = np.arccos(np.clip(cosines[index], -1.0, 1.0))
    energy = np.sum((rows_a @ (basis_a @ Y[:, index])) ** 2) + np.sum(
        (rows_b @ (basis_b @ Zt[index])) ** 2
    )
    residual = (
        np.sum((rows_a - (rows_a @ basis_a) @ basis_a.T) ** 2)
        + np.sum((rows_b - (rows_b @ basis_b) @ basis_b.T) ** 2)
    )
    n_features = rows_a.shape[1]
    dim = max(basis_a.shape[1], basis_b.shape[1])
    n_entries = rows_a.size + rows_b.size
    # Degrees of freedom of the residuals of two rank-d fits.
    free = max(
        sum(max(rows.shape[0] - basis.shape[1], 0) * (n_features - basis.shape[1])
            - (1 - share) * rows.size
            for rows, basis, share in zip((rows_a, rows_b), (basis_a, basis_b), observed_shares)),
        1,
    )
    mean_square = (np.sum(rows_a**2) + np.sum(rows_b**2)) / n_entries
    sigma2 = max(residual / free, _NOISE_FLOOR * mean_square)
    return float(energy * np.sin(theta / 2) ** 2 / (sigma2 * max(n_features - dim, 1)))
