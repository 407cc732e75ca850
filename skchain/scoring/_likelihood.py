"""The unsupervised ``score``: how likely held-out trajectories are under the fitted parts.

Each part is modelled as probabilistic PCA with the segmentation's basis:
its rows' coefficients in the part's subspace are Gaussian (their mean and
covariance over the part's rows), and what lies off the subspace is
isotropic noise of one variance for the whole scene. The parts, weighted by
their share of the rows, and a broad background for outliers make a
mixture; :func:`mixture_log_likelihood` is a row's log-density under it.

Cross-validated, that likelihood would prefer too few parts. A residual to
a subspace fitted on ``n`` rows carries the subspace's own estimation
error: on average ``1 + d / n`` times the noise for a held-out row, and a
part split in two doubles that error. Two linked parts whose subspaces
share all but one direction then predict held-out rows better merged than
apart: on 6 scenes of the 10-part person, ``GridSearchCV`` over 8 to 12
parts picked 8 or 9 in 5 (``benchmarks/n_clusters.py --grid-search``
measures the corrected score). Each
held-out residual is therefore divided by ``1 + h``, with ``h`` the row's
leverage on the part's fitted coefficients (the classical variance of a
prediction from a least-squares fit; about ``d / n``, a little more for a
held-out row of a small part). What remains judges the parts as if their
subspaces were known: a merged pair pays for its extra direction in every
row it holds, and a part cut in two gains nothing but pays for the cut in
the rows' mixture weights. The division has no matching normalizer, so the
result compares fits on the same rows; it is not a calibrated density.
"""

from typing import NamedTuple

import numpy as np
from scipy.special import logsumexp

from ..missing import observed_coefficients
from ..utils import NOISE_VARIANCE_FLOOR


class PartDensities(NamedTuple):
    """What :func:`mixture_log_likelihood` needs of a fit; :func:`fit_part_densities` builds it.

    Parts that kept no rows are left out.
    """

    bases: tuple
    offsets: tuple
    log_weights: np.ndarray  # one per part, then the background's
    means: tuple  # of the coefficients, one per part
    covariances: tuple  # of the coefficients
    inverse_grams: tuple  # pseudo-inverse of the coefficients' Gram matrix
    noise_variance: float  # per coordinate, off the subspaces
    background_mean: np.ndarray
    background_variance: float
    n_fit: int  # rows the model was fitted on


def part_coefficients(rows, basis, offset=None):
    """Coefficients of each row in one subspace, fitted to its observed entries.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        ``NaN`` where unobserved.
    basis : ndarray of shape (n_features, dim)
        Orthonormal.
    offset : ndarray of shape (n_features,), default=None
        A point of the subspace (None: a linear subspace).

    Returns
    -------
    coefficients : ndarray of shape (n_rows, dim)
    energy : ndarray of shape (n_rows,)
        Squared residual over the observed entries.
    n_observed : ndarray of shape (n_rows,)
        Observed entries of each row.
    log_det_gram : ndarray of shape (n_rows,)
        ``log det`` of the Gram matrix of the basis's observed rows: 0 for a
        complete row; the volume by which the coefficients' density
        differs from that of the observed entries along the subspace. Set
        to 0 where a row has fewer observed entries than ``dim`` (its
        coefficients are not determined; the estimators label it -1).

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.scoring import part_coefficients
    >>> basis = np.eye(4)[:, :1]  # the x of the first frame
    >>> rows = np.array([[5.0, 1.0, 1.0, 1.0], [5.0, 1.0, np.nan, np.nan]])
    >>> coefficients, energy, n_observed, log_det = part_coefficients(rows, basis)
    >>> np.round(coefficients, 6).ravel().tolist(), np.round(energy, 6).tolist(), n_observed.tolist()
    ([5.0, 5.0], [3.0, 1.0], [4, 2])
    """
    values = rows if offset is None else rows - offset
    observed = ~np.isnan(values)
    n_observed = observed.sum(axis=1)
    dim = basis.shape[1]
    coefficients = np.zeros((len(rows), dim))
    energy = np.empty(len(rows))
    log_det_gram = np.zeros(len(rows))
    complete = n_observed == rows.shape[1]
    if complete.any():
        coefficients[complete] = values[complete] @ basis
        # The residual itself, not |v|^2 - |a|^2, which cancels on
        # uncentered coordinates far from the origin.
        energy[complete] = np.sum((values[complete] - coefficients[complete] @ basis.T) ** 2, axis=1)
    gappy = ~complete
    if gappy.any():
        weights = observed[gappy].astype(float)
        known = np.where(observed[gappy], values[gappy], 0.0)
        if dim:
            coefficients[gappy], grams = observed_coefficients(known, weights, basis)
            determined = n_observed[gappy] >= dim
            sign, log_det = np.linalg.slogdet(np.moveaxis(grams, -1, 0))
            log_det_gram[gappy] = np.where(determined & (sign > 0), log_det, 0.0)
        energy[gappy] = np.sum((weights * (known - coefficients[gappy] @ basis.T)) ** 2, axis=1)
    return coefficients, energy, n_observed, log_det_gram


def fit_part_densities(rows, labels, bases, offsets=None):
    """Each part's coefficient distribution, the scene's noise and the background, from a fit.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        The rows the estimator was fitted on, in the coordinates of its
        subspaces (``NaN`` where unobserved).
    labels : ndarray of shape (n_rows,)
        Their parts, -1 for outliers.
    bases : sequence of ndarray of shape (n_features, dim_k)
        The parts' orthonormal bases.
    offsets : sequence of ndarray of shape (n_features,), default=None
        A point of each subspace, for affine ones; a ``NaN`` point marks a
        part with no rows.

    Returns
    -------
    PartDensities
    """
    n_features = rows.shape[1]
    kept = {key: [] for key in ("bases", "offsets", "counts", "means", "covariances", "inverse_grams")}
    residual = dof = 0.0
    for k, basis in enumerate(bases):
        offset = None if offsets is None else offsets[k]
        members = rows[labels == k]
        if len(members) == 0 or (offset is not None and np.isnan(offset).any()):
            continue
        coefficients, energy, n_observed, _ = part_coefficients(members, basis, offset)
        dim = basis.shape[1]
        residual += energy.sum()
        # A subspace fitted to n rows leaves them (1 - d/n) of the noise's
        # degrees of freedom off it.
        dof += max(1.0 - dim / len(members), 0.0) * np.maximum(n_observed - dim, 0).sum()
        kept["bases"].append(basis)
        kept["offsets"].append(np.zeros(n_features) if offset is None else offset)
        kept["counts"].append(len(members))
        kept["means"].append(coefficients.mean(axis=0))
        centered = coefficients - coefficients.mean(axis=0)
        kept["covariances"].append(centered.T @ centered / len(members))
        kept["inverse_grams"].append(np.linalg.pinv(coefficients.T @ coefficients))
    background_mean = np.nan_to_num(_column_means(rows))
    background_variance = float(np.nanmean((rows - background_mean) ** 2)) if np.isfinite(rows).any() else 1.0
    floor = NOISE_VARIANCE_FLOOR * max(background_variance, np.finfo(float).tiny)
    noise_variance = max(residual / dof if dof > 0 else background_variance, floor)
    n_outliers = int(np.sum(labels < 0))
    # The background keeps at least one row's weight: a held-out outlier of
    # a fit that found none is unlikely, not impossible.
    counts = np.array([*kept["counts"], max(n_outliers, 1)], dtype=float)
    return PartDensities(
        bases=tuple(kept["bases"]),
        offsets=tuple(kept["offsets"]),
        log_weights=np.log(counts / counts.sum()),
        means=tuple(kept["means"]),
        covariances=tuple(kept["covariances"]),
        inverse_grams=tuple(kept["inverse_grams"]),
        noise_variance=float(noise_variance),
        background_mean=background_mean,
        background_variance=max(background_variance, floor),
        n_fit=len(rows),
    )


def _column_means(rows):
    observed = ~np.isnan(rows)
    sums = np.where(observed, rows, 0.0).sum(axis=0)
    counts = observed.sum(axis=0)
    return np.divide(sums, counts, out=np.full(rows.shape[1], np.nan), where=counts > 0)


def mixture_log_likelihood(rows, densities):
    """Log-density of each row under the fitted parts and the background, on its observed entries.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
        In the coordinates of the subspaces, ``NaN`` where unobserved.
    densities : PartDensities

    Returns
    -------
    log_likelihood : ndarray of shape (n_rows,)
    """
    noise = densities.noise_variance
    columns = []
    for basis, offset, log_weight, mean, covariance, inverse_gram in zip(
        densities.bases,
        densities.offsets,
        densities.log_weights,
        densities.means,
        densities.covariances,
        densities.inverse_grams,
    ):
        coefficients, energy, n_observed, log_det_gram = part_coefficients(rows, basis, offset)
        dim = basis.shape[1]
        leverage = np.einsum("ij,jk,ik->i", coefficients, inverse_gram, coefficients)
        # The coefficients' spread includes the noise along the subspace.
        cholesky = np.linalg.cholesky(covariance + noise * np.eye(dim))
        whitened = np.linalg.solve(cholesky, (coefficients - mean).T)
        # On a row with gaps, the observed entries along the subspace are
        # the coefficients mapped by the basis's observed rows: their
        # density is the coefficients' divided by that map's volume.
        in_subspace = -0.5 * (
            np.sum(whitened**2, axis=0)
            + 2.0 * np.log(np.diag(cholesky)).sum()
            + dim * np.log(2 * np.pi)
            + log_det_gram
        )
        off_subspace = -0.5 * (
            energy / (noise * (1.0 + leverage)) + np.maximum(n_observed - dim, 0) * np.log(2 * np.pi * noise)
        )
        columns.append(log_weight + in_subspace + off_subspace)
    deviations = rows - densities.background_mean
    spread = densities.background_variance
    n_observed = np.sum(~np.isnan(deviations), axis=1)
    background = np.nansum(deviations**2, axis=1) / spread + n_observed * np.log(2 * np.pi * spread)
    columns.append(densities.log_weights[-1] - 0.5 * background)
    return logsumexp(np.array(columns), axis=0)


def density_penalty(densities):
    """The Bayesian information criterion's penalty per row for the parts' densities.

    Each part's coefficient mean, covariance and weight are free
    parameters, ``d + d (d + 1) / 2 + 1`` for a part of dimension ``d``,
    as ``sklearn.mixture.GaussianMixture`` counts a component's for its
    ``bic``;
    the noise variance is one more. The bases are not counted: the
    leverage correction of :func:`mixture_log_likelihood` already judges
    each part as if its subspace were known.

    Parameters
    ----------
    densities : PartDensities

    Returns
    -------
    penalty : float
        ``n_params * log(n_fit) / (2 * n_fit)``, in nats per row.
    """
    dims = np.array([basis.shape[1] for basis in densities.bases])
    n_params = float(np.sum(dims + dims * (dims + 1) / 2 + 1)) + 1.0
    n_fit = max(densities.n_fit, 2)
    return n_params * np.log(n_fit) / (2.0 * n_fit)
