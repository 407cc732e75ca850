"""K-subspaces: alternate fitting one linear subspace per segment and reassigning rows."""

import numpy as np

from ...subspace import (
    LOO_MAX_ROWS,
    distances_to_subspaces,
    gram_basis,
    leave_one_out_residuals,
    residuals_to_subspace,
    subspace_basis,
)

# A segment with more than this many times as many rows as columns gets
# its basis and residual from the Gram matrix of its columns.
_GRAM_ROWS = 4


def k_subspaces(X, labels, n_clusters, dim, *, max_iter=30, leave_one_out=False):
    """Alternate fitting one linear subspace per segment and reassigning rows.

    Returns the labels and the number of rounds run.
    """
    labels = labels.copy()
    # A segment's distances depend on its members only; late rounds move a
    # few rows, so the segments they leave untouched keep last round's.
    fitted = [(None, None)] * n_clusters  # (members, distances) per segment
    for n_iter in range(1, max_iter + 1):
        distances = np.full((X.shape[0], n_clusters), np.inf)
        starved = []
        for k in range(n_clusters):
            members = np.flatnonzero(labels == k)
            if members.size <= dim + 1:
                starved.append((k, members))
                continue
            if fitted[k][0] is None or not np.array_equal(members, fitted[k][0]):
                fitted[k] = (members, _segment_distances(X, members, dim, leave_one_out))
            distances[:, k] = fitted[k][1]
        for k, members in starved:
            # Too few rows to fit (and check) a subspace: they stay.
            distances[members] = np.inf
            distances[members, k] = 0.0
        new = distances.argmin(axis=1)
        new = reseed_starved(X, new, distances, n_clusters, dim)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels, n_iter


def _segment_distances(X, members, dim, leave_one_out):
    """Distance of every row to the subspace of ``members``.

    With ``leave_one_out``, each member's is to the subspace of the other
    members (segments of up to ``LOO_MAX_ROWS`` rows).
    """
    rows = X[members]
    own = None
    if not (leave_one_out and members.size <= LOO_MAX_ROWS):
        basis = segment_basis(rows, dim)
    elif _tall(rows):
        basis, own = segment_basis(rows, dim), leave_one_out_residuals(rows, dim)
    else:
        # The leave-one-out residuals start from the segment's SVD, whose
        # basis is the one segment_basis would compute again.
        own, basis = leave_one_out_residuals(rows, dim, return_basis=True)
    column = distances_to_subspaces(X, [basis])[:, 0]
    if own is not None:
        column[members] = own
    return column


def _tall(rows):
    """Whether a segment is tall enough for its Gram matrix to serve instead of an SVD."""
    return rows.shape[0] > _GRAM_ROWS * rows.shape[1]


def segment_basis(rows, dim):
    """A segment's ``dim``-dimensional basis, by the small Gram matrix when the segment is tall.

    The sparse path's segments are thousands of rows of a few dozen
    principal coordinates: the eigenvectors of ``rows.T @ rows`` give the
    same basis several times faster than an SVD of the rows (k-subspaces
    fits one per segment per round). Short segments take the SVD.
    """
    if _tall(rows):
        return gram_basis(rows, dim)
    return subspace_basis(rows, dim)


def reseed_starved(X, labels, distances, n_clusters, dim):
    """Give a segment too small for its subspace the worst fits of the worst segment.

    As in k-means with an empty cluster: the segment with the largest total
    residual most likely holds two parts, and its worst-fitting rows belong
    to the one its subspace does not explain.
    """
    rows = np.arange(X.shape[0])
    for k in range(n_clusters):
        counts = np.bincount(labels, minlength=n_clusters)
        if counts[k] > dim + 1:
            continue
        own = np.where(np.isfinite(distances[rows, labels]), distances[rows, labels], 0.0)
        cost = np.bincount(labels, weights=own**2, minlength=n_clusters)
        cost[counts <= 2 * (dim + 2)] = -np.inf  # donors must stay large enough
        donor = int(np.argmax(cost))
        if not np.isfinite(cost[donor]):
            break
        members = np.flatnonzero(labels == donor)
        worst = members[np.argsort(own[members])[-(dim + 2) :]]
        labels = labels.copy()
        labels[worst] = k
    return labels


def refit_segments(X, labels, n_clusters, dim, max_iter=10):
    """A few rounds of k-subspaces and the residual left: a candidate's cost."""
    labels, _ = k_subspaces(X, labels, n_clusters, dim, max_iter=max_iter)
    return labels, total_residual(X, labels, n_clusters, dim)


def total_residual(X, labels, n_clusters, dim):
    """Sum of squared distances of the rows to their segment's fitted subspace."""
    total = 0.0
    for k in range(n_clusters):
        total += segment_residual(X[labels == k], dim)
    return total


def segment_residual(rows, dim):
    """Squared distance of ``rows`` to their best ``dim``-dimensional subspace (0 up to ``dim`` rows)."""
    if rows.shape[0] <= dim:
        return 0.0
    if _tall(rows):
        residuals = residuals_to_subspace(rows, gram_basis(rows, dim))
        return float(np.einsum("ij,ij->", residuals, residuals))
    s = np.linalg.svd(rows, compute_uv=False)
    return float(np.sum(s[dim:] ** 2))


def part_subspaces(X, labels, n_clusters, dim):
    """Orthonormal basis of each part's subspace (no columns for an empty part)."""
    return [
        subspace_basis(X[labels == k], min(dim, np.count_nonzero(labels == k)))
        if np.any(labels == k)
        else np.zeros((X.shape[1], 0))
        for k in range(n_clusters)
    ]
