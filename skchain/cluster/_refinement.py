"""Robust segment subspaces and the reassignment of trajectories to them."""

import numpy as np

from ..subspace import distances_to_subspaces

REFINE_MODES = ("conservative", "nearest")

# Consistency constant of the median absolute residual for Gaussian noise.
_MAD_TO_SIGMA = 1.4826


def fit_segment_subspaces(X, labels, n_clusters, dim, *, n_trims=2, threshold=3.0):
    """Fit one linear subspace per segment, robust to a few wrong members.

    A least-squares fit (SVD) lets one far-away trajectory tilt the whole
    subspace; after each fit the members whose residual exceeds
    ``threshold`` robust standard deviations are left out of the next fit.

    Parameters
    ----------
    X : ndarray of shape (n_samples, n_features)
    labels : ndarray of shape (n_samples,)
        Segment of each row in ``0 .. n_clusters - 1``; other values (-1)
        belong to no segment.
    n_clusters : int
    dim : int
        Dimension of each subspace, lowered for segments with fewer rows.
    n_trims : int, default=2
        Number of refits without the worst members.
    threshold : float, default=3.0
        Robust standard deviations beyond which a member is left out.

    Returns
    -------
    bases : list of ndarray of shape (n_features, dim_k)
        Orthonormal bases; an empty segment gets a basis with 0 columns.
    scales : ndarray of shape (n_clusters,)
        Robust standard deviation of each segment's residuals.
    """
    bases, scales = [], np.empty(n_clusters)
    for k in range(n_clusters):
        members = X[labels == k]
        d = min(dim, members.shape[0], X.shape[1])
        fit_rows = members
        for trim in range(n_trims + 1):
            basis = _top_right_singular_vectors(fit_rows, d)
            residuals = distances_to_subspaces(members, [basis])[:, 0]
            scale = _MAD_TO_SIGMA * np.median(residuals) if residuals.size else 0.0
            if trim == n_trims:
                break
            keep = residuals <= threshold * scale
            # Keep the fit determined: never trim below d + 1 rows.
            if np.count_nonzero(keep) <= d:
                break
            fit_rows = members[keep]
        bases.append(basis)
        scales[k] = scale
    return bases, scales


def refine_labels(X, labels, n_clusters, dim, *, mode="conservative", threshold=5.0, max_iter=10):
    """Reassign rows to segment subspaces fitted to the current labels.

    Parameters
    ----------
    X : ndarray of shape (n_samples, n_features)
    labels : ndarray of shape (n_samples,)
    n_clusters, dim : int
        Number of segments and dimension of their subspaces.
    mode : {"conservative", "nearest"}, default="conservative"
        - ``"nearest"``: every row goes to its nearest subspace (k-subspaces
          iterations). Exact for well-separated subspaces, but pulls points
          of a degenerate (lower-dimensional) motion into a larger subspace
          that nearly contains it.
        - ``"conservative"``: a row moves only when it is an outlier of its
          own segment (residual above ``threshold`` robust standard
          deviations) and an inlier of another; it then joins the segment
          where its residual is smallest in standard deviations.
    threshold : float, default=5.0
        Robust standard deviations for ``"conservative"``.
    max_iter : int, default=10
        Maximum number of fit-and-reassign rounds; stops earlier when no
        label changes.

    Returns
    -------
    labels : ndarray of shape (n_samples,)
    n_iter : int
        Rounds run.
    """
    labels = labels.copy()
    rows = np.arange(X.shape[0])
    for n_iter in range(1, max_iter + 1):
        bases, scales = fit_segment_subspaces(X, labels, n_clusters, dim)
        residuals = distances_to_subspaces(X, bases)
        if mode == "nearest":
            new = residuals.argmin(axis=1)
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                # Empty or exact segments: 0/0 -> never an inlier target.
                in_sigmas = np.where(scales > 0, residuals / scales, np.inf)
            best = in_sigmas.argmin(axis=1)
            moves = (in_sigmas[rows, labels] > threshold) & (
                in_sigmas[rows, best] <= threshold
            )
            new = np.where(moves, best, labels)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels, n_iter


def _top_right_singular_vectors(rows, d):
    if d == 0:
        return np.zeros((rows.shape[1], 0))
    _, _, vt = np.linalg.svd(rows, full_matrices=False)
    return vt[:d].T
