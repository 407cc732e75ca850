"""The RANSAC search for one segment's subspace: minimal samples, scores, the refit."""

import numpy as np

from ..missing import fit_observed_subspace, gappy_distances
from ..subspace import distances_to_subspaces, residuals_to_subspace
from ..utils import OBSERVED_ROUNDING, RESIDUAL_ROUNDING, blocks, rms_norm

# An inlier lies within this many typical inlier residuals of its part's
# subspace. Inlier residuals of Gaussian noise concentrate near their typical
# value (they are chi-distributed with 2F - d degrees of freedom), so a small
# multiple keeps them all while rejecting trajectories that belong elsewhere.
# SubspaceRANSAC's typical residual is the median.
OUTLIER_RESIDUALS = 2.5

# Trials are drawn and scored this many at a time, in one batched product.
_BATCH = 64


def best_subspace(rows, dim, rng, *, max_trials, residual_threshold, stop_probability):
    """Best ``dim``-dimensional subspace over minimal samples of ``rows``, refitted.

    Each trial spans ``dim`` rows drawn at random and is scored by the median
    residual of the other rows (least median of squares) or, with a
    ``residual_threshold``, by the rows within it. Trials stop once one
    all-inlier sample has been drawn with ``stop_probability`` (at the
    inlier ratio of the best trial so far) or after ``max_trials``. The
    winner is refitted by least squares to its inliers.

    Parameters
    ----------
    rows : ndarray of shape (n_rows, n_features)
    dim : int
    rng : numpy.random.RandomState
    max_trials : int
    residual_threshold : float or None
        None: the threshold is ``OUTLIER_RESIDUALS`` median residuals.
    stop_probability : float

    Returns
    -------
    basis : ndarray of shape (n_features, dim)
    inliers : ndarray of bool, shape (n_rows,)
    threshold : float
        The inlier threshold on the distance to ``basis``.
    n_trials : int
    """
    m = rows.shape[0]
    scale = rms_norm(rows)
    best_score, best_basis = np.inf, None
    needed, n_trials = max_trials, 0
    while n_trials < min(needed, max_trials):
        batch = min(_BATCH, max_trials - n_trials)
        samples = np.argsort(rng.random_sample((batch, m)), axis=1)[:, :dim]
        bases, _ = np.linalg.qr(np.swapaxes(rows[samples], 1, 2))
        residuals = _trial_distances(rows, bases)
        if residual_threshold is None:
            # Least median of squares: no threshold needed to score. The
            # sampled rows fit exactly and would drag the median to 0 in
            # a small segment: only the others count.
            unsampled = residuals.copy()
            np.put_along_axis(unsampled, samples, np.nan, axis=1)
            scores = np.nanmedian(unsampled, axis=1)
        else:
            scores = -np.count_nonzero(residuals <= residual_threshold, axis=1)
        k = int(np.argmin(scores))
        if scores[k] < best_score:
            best_score, best_basis = scores[k], bases[k]
            best_residuals = distances_to_subspaces(rows, [best_basis])[:, 0]
            best_sample = samples[k]
        n_trials += batch
        threshold = inlier_threshold(np.delete(best_residuals, best_sample), scale, residual_threshold)
        inlier_ratio = np.count_nonzero(best_residuals <= threshold) / m
        needed = _trials_needed(inlier_ratio, dim, stop_probability)
    # Refit on the winner's inliers by least squares; its own sample
    # (residual 0) says nothing about the noise.
    not_sampled = np.ones(m, dtype=bool)
    not_sampled[best_sample] = False
    threshold = inlier_threshold(best_residuals[not_sampled], scale, residual_threshold)
    inliers = best_residuals <= threshold
    if np.count_nonzero(inliers) >= dim:
        _, _, vt = np.linalg.svd(rows[inliers], full_matrices=False)
        basis = vt[:dim].T
        residuals = distances_to_subspaces(rows, [basis])[:, 0]
        threshold = inlier_threshold(residuals, scale, residual_threshold)
        inliers = residuals <= threshold
    else:
        basis = best_basis
    return basis, inliers, threshold, n_trials


def refit_on_observed(rows, weights, inliers, basis, residual_threshold):
    """The winner refitted to its inliers' observed entries; every row judged on its own.

    ``rows`` are complete, their gaps (``weights`` 0) filled. A fill errs
    by several times the noise, and on exact tracks it is the only residual
    there is: judged on the filled rows, every track with gaps would lie
    farther than ``OUTLIER_RESIDUALS`` median residuals of the complete
    ones. Here the subspace is fitted to the observed entries of the
    inliers (alternating least squares from their fill) and each row's
    distance is that of its observed entries
    (:func:`~skchain.missing.gappy_distances`), the threshold drawn from
    those distances (``OUTLIER_RESIDUALS`` medians, at least
    ``OBSERVED_ROUNDING`` of the data's size).

    Returns
    -------
    basis : ndarray of shape (n_features, dim)
    inliers : ndarray of bool, shape (n_rows,)
    threshold : float
    fitted : tuple or None
        The refit, ``fit_observed_subspace``'s basis and completion of the
        returned inliers' rows, when it was fitted to exactly those rows;
        None otherwise.
    """
    dim = basis.shape[1]
    fitted = None
    if np.count_nonzero(inliers) > dim:
        fitted = fit_observed_subspace(rows[inliers], weights[inliers], rows[inliers], dim)
        basis = fitted[0]
    seen = np.where(weights > 0, rows, np.nan)
    distances = gappy_distances(seen, [basis])[:, 0]
    threshold = inlier_threshold(distances, rms_norm(rows), residual_threshold, rounding=OBSERVED_ROUNDING)
    judged = distances <= threshold
    if not np.array_equal(judged, inliers):
        fitted = None
    return basis, judged, threshold, fitted


def inlier_threshold(residuals, scale, residual_threshold=None, *, rounding=RESIDUAL_ROUNDING):
    """The given threshold, or ``OUTLIER_RESIDUALS`` median residuals above ``rounding * scale``."""
    if residual_threshold is not None:
        return float(residual_threshold)
    # Noise-free data: residuals are rounding errors (or, measured on
    # observed entries, the fit's precision), and so would be a threshold
    # drawn from them alone.
    return float(max(OUTLIER_RESIDUALS * np.median(residuals), rounding * scale))


def _trial_distances(rows, bases):
    """Distance of every row to every trial's subspace, (n_trials, n_rows).

    Trials go in blocks, so that their residual vectors (each as large as
    ``rows``) stay within ``BLOCK_ENTRIES`` numbers at once.
    """
    distances = np.empty((len(bases), len(rows)))
    for trials in blocks(len(bases), rows.size):
        residuals = residuals_to_subspace(rows, bases[trials])
        distances[trials] = np.sqrt(np.einsum("tmf,tmf->tm", residuals, residuals))
    return distances


def _trials_needed(inlier_ratio, dim, probability):
    """Samples needed to draw one all-inlier sample with ``probability``."""
    good = inlier_ratio**dim
    if good >= 1.0:
        return 1
    if good <= 0.0 or probability >= 1.0:
        return np.inf
    return int(np.ceil(np.log(1.0 - probability) / np.log(1.0 - good)))
