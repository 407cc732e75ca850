"""Segment labels for tracks seen in only a few frames, from what was seen of them.

A track observed in ``n`` frames has ``2 * n`` observed coordinates. Fitted
to a segment's ``dim``-dimensional (affine) subspace on those coordinates
only, its residual keeps ``2 * n - dim`` degrees of freedom: with Gaussian
noise of variance ``sigma**2`` per coordinate, the residual's energy over
``sigma**2`` follows a chi-square law with that many degrees of freedom,
whatever frames the track was seen in. So a short track is compared with a
segment in the segment's own noise units, against the chi-square quantile
of its own degrees of freedom: a track of 3 frames is judged as fairly as
one of 30. A track with no degree of freedom left (``2 * n <= dim``) fits
every subspace exactly and cannot be told.
"""

import numpy as np
from scipy.stats import chi2

from ._batched import ridged_solve, weighted_grams

# Quantile of the chi-square law a track's residual must stay below to fit
# a segment: one track in a thousand of the segment's own would be refused.
FIT_QUANTILE = 0.999


def observed_fit(rows, weights, bases, means=None):
    """Residual energy and degrees of freedom of each row to each subspace, on its observed entries.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        Anything where unobserved.
    weights : ndarray of shape (n_rows, n_features)
        1 where observed, 0 where not.
    bases : sequence of ndarray of shape (n_features, dim_k)
        Orthonormal bases.
    means : sequence of ndarray of shape (n_features,), default=None
        A point of each subspace (None: linear subspaces); a ``NaN`` point
        marks an empty segment, which no row fits.

    Returns
    -------
    energy : ndarray of shape (n_rows, n_subspaces)
        Sum of squared residuals over the observed entries, each row's
        coefficients fitted to those entries (``inf`` for an empty segment).
    dof : ndarray of int, shape (n_rows, n_subspaces)
        Observed entries less the subspace's dimension (at most 0: the row
        cannot be told).

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing._assign import observed_fit
    >>> basis = np.eye(4)[:, :1]  # the x of the first frame
    >>> rows = np.array([[5.0, 1.0, 1.0, 1.0], [5.0, 1.0, 0.0, 0.0]])
    >>> weights = np.array([[1.0, 1.0, 1.0, 1.0], [1.0, 1.0, 0.0, 0.0]])
    >>> energy, dof = observed_fit(rows, weights, [basis])
    >>> energy.ravel().tolist(), dof.ravel().tolist()
    ([3.0, 1.0], [3, 1])
    """
    n_observed = weights.sum(axis=1)
    energy = np.empty((len(rows), len(bases)))
    dof = np.empty((len(rows), len(bases)), dtype=int)
    for k, basis in enumerate(bases):
        mean = None if means is None else means[k]
        dof[:, k] = np.round(n_observed).astype(int) - basis.shape[1]
        if mean is not None and np.isnan(mean).any():
            energy[:, k] = np.inf
            continue
        values = np.where(weights > 0, rows if mean is None else rows - mean, 0.0)
        if basis.shape[1] == 0:
            energy[:, k] = np.sum(values**2, axis=1)
            continue
        coefficients, _ = observed_coefficients(values, weights, basis)
        residual = weights * (values - coefficients @ basis.T)
        energy[:, k] = np.sum(residual**2, axis=1)
    return energy, dof


def observed_coefficients(values, weights, basis):
    """Each row's coefficients in ``basis`` by ridged least squares on its observed entries.

    Parameters
    ----------
    values : ndarray of shape (n_rows, n_features)
        0 (or anything finite) where unobserved.
    weights : ndarray of shape (n_rows, n_features)
        1 where observed, 0 where not.
    basis : ndarray of shape (n_features, dim)
        Orthonormal, ``dim >= 1``.

    Returns
    -------
    coefficients : ndarray of shape (n_rows, dim)
    grams : ndarray of shape (dim, dim, n_rows)
        The Gram matrix of each row's observed basis rows, batch last.
    """
    grams = weighted_grams(weights, basis)
    return ridged_solve(grams, (weights * values) @ basis)[0], grams


def observed_residuals(rows, weights, bases):
    """Root-mean-square residual of each row's observed entries to each subspace.

    Each row's coefficients are fitted to its observed entries only
    (:func:`observed_fit`); the residual energy is divided by the observed
    entries left over after the fit, so rows seen in different frames
    compare.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
    weights : ndarray of shape (n_rows, n_features)
        1 where observed, 0 where not.
    bases : sequence of ndarray of shape (n_features, dim_k)

    Returns
    -------
    residuals : ndarray of shape (n_rows, n_bases)
    """
    energy, dof = observed_fit(rows, weights, bases)
    return np.sqrt(energy / np.maximum(dof, 1))


def segment_noise(energy, dof):
    """Robust noise variance per coordinate from a segment's own rows.

    The median of each row's residual energy per degree of freedom, divided
    by the median of a chi-square per degree of freedom (Wilson-Hilferty),
    so that it estimates ``sigma**2`` for rows of any length.

    Parameters
    ----------
    energy, dof : ndarray of shape (n_rows,)
        The segment's rows to its own subspace (:func:`observed_fit`).

    Returns
    -------
    variance : float
        ``nan`` when no row has a degree of freedom.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing._assign import segment_noise
    >>> rng = np.random.default_rng(0)
    >>> dof = rng.integers(4, 40, size=2000)
    >>> energy = 9.0 * rng.chisquare(dof)  # sigma = 3
    >>> round(segment_noise(energy, dof), 1)
    9.0
    """
    told = dof > 0
    if not told.any():
        return float("nan")
    nu = dof[told].astype(float)
    chi2_median = (1.0 - 2.0 / (9.0 * nu)) ** 3
    return float(np.median(energy[told] / nu) / np.median(chi2_median))


def label_on_observed(energy, dof, noise, *, quantile=None, floor=0.0, per_dof=None, log_prior=None):
    """The segment each row fits best in noise units, or -1.

    Parameters
    ----------
    energy, dof : ndarray of shape (n_rows, n_segments)
        From :func:`observed_fit`.
    noise : ndarray of shape (n_segments,)
        Each segment's noise variance per coordinate (:func:`segment_noise`);
        ``nan`` for a segment that takes no row.
    quantile : float, default=None
        ``FIT_QUANTILE`` by default. A row fits a segment when its residual energy over the segment's
        noise is below this quantile of the chi-square law of the row's
        degrees of freedom.
    floor : float, default=0.0
        Noise variance below which no segment's is taken (the rounding
        level of noise-free data, where a segment's own noise is 0).
    per_dof : ndarray of shape (n_segments,), default=None
        A looser bound per degree of freedom, in noise units, that a row
        may use instead (a segment's threshold for its complete rows, so
        that a short row is never judged more strictly than a long one).
    log_prior : ndarray of shape (n_rows, n_segments), default=None
        Added to the log tail probabilities before the best fitting segment
        is chosen (the segments of a row's image neighbors, say); it never
        makes a segment that does not fit eligible.

    Returns
    -------
    labels : ndarray of int, shape (n_rows,)
        Index of the fitting segment with the largest tail probability
        (times the prior);
        -1 for a row with no degree of freedom or fitting none.
    too_short : ndarray of bool, shape (n_rows,)
        Rows with no degree of freedom left for any segment.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing._assign import label_on_observed
    >>> energy = np.array([[2.0, 40.0], [50.0, 60.0], [0.0, 0.0]])
    >>> dof = np.array([[4, 4], [4, 4], [0, 0]])
    >>> labels, too_short = label_on_observed(energy, dof, np.array([1.0, 1.0]))
    >>> labels.tolist(), too_short.tolist()
    ([0, -1, -1], [False, False, True])
    """
    noise = np.asarray(noise, dtype=float)
    # A segment without a noise estimate (no member with a degree of
    # freedom) takes no row.
    known = np.isfinite(noise)
    noise = np.maximum(np.where(known, noise, 1.0), floor)
    noise = np.where(noise > 0, noise, np.finfo(float).tiny)
    told = dof > 0
    nu = np.maximum(dof, 1)
    with np.errstate(over="ignore", invalid="ignore"):
        statistic = np.where(known, energy / noise, np.inf)
    log_tail = np.where(told, chi2.logsf(statistic, nu), -np.inf)
    limit = chi2.ppf(FIT_QUANTILE if quantile is None else quantile, nu)
    if per_dof is not None:
        limit = np.maximum(limit, np.asarray(per_dof, dtype=float) * nu)
    fits = told & (statistic <= limit)
    if log_prior is not None:
        log_tail = log_tail + log_prior
    log_tail = np.where(fits, log_tail, -np.inf)
    labels = np.argmax(log_tail, axis=1)
    too_short = ~told.any(axis=1)
    labels = np.where(fits.any(axis=1), labels, -1)
    return labels, too_short
