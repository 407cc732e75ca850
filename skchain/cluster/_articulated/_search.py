"""Search over whole parts after k-subspaces: re-split linked pairs, merge one pair and split another.

k-subspaces moves one row at a time, so it stops where a part is cut in
the wrong place between two linked parts, or where two parts are merged
while another is split in two: every single move then raises the
residual. These moves change whole groups of rows at once and are kept
only when they lower the total residual (the ensemble's own criterion),
so the search can only improve on the labels it starts from.

Both moves solve small two-subspace problems: the rows of one or two
segments, in the principal coordinates of those rows alone (``2 * dim +
_LOCAL_MARGIN`` of them). The part of a row outside that span is the
same whichever side it goes to, so the choice is unchanged, and each
problem costs a few small batched eigendecompositions instead of SVDs of
whole trajectories. Many starts (cuts across the image) run as one batch.
"""

import numpy as np

from ...subspace import distances_to_subspaces
from ._k_subspaces import k_subspaces, segment_residual, total_residual

# Principal coordinates beyond 2 * dim that a local problem keeps.
_LOCAL_MARGIN = 4
# Where the re-split of a pair cuts the line joining the two parts' centers.
_CUT_QUANTILES = np.linspace(0.1, 0.9, 17)
# Where the split of one segment cuts its two image axes.
_SPLIT_QUANTILES = (0.25, 0.5, 0.75)
# Splits started from two far-apart seeds and their nearest members.
_SEEDED_SPLITS = 6
# Merge-and-split candidates (by predicted gain) refitted in full.
_TOP_CANDIDATES = 8
# A move must lower the total residual by this share to count.
_MIN_GAIN = 1e-9


def search_parts(rows, labels, n_clusters, dim, neighbors, positions, *, random_state, max_rounds=3):
    """Labels whose total residual is no larger, after rounds of whole-part moves.

    Parameters
    ----------
    rows : ndarray of shape (n_samples, n_features)
        The rows k-subspaces segmented.
    labels : ndarray of shape (n_samples,)
        Its labels, in ``range(n_clusters)``.
    neighbors : ndarray of shape (n_samples, n_neighbors)
        Each row's nearest rows in the image (itself excluded): two
        segments are adjacent when a row of one has a row of the other
        among them.
    positions : ndarray of shape (n_samples, 2)
        Each row's mean image position, where the moves cut.
    random_state : numpy.random.RandomState
        Draws the seeds of the seeded splits.
    """
    labels = labels.copy()
    for _ in range(max_rounds):
        before = labels
        labels = resplit_pairs(rows, labels, n_clusters, dim, neighbors, positions)
        labels = merge_and_split(rows, labels, n_clusters, dim, neighbors, positions, random_state)
        if np.array_equal(labels, before):
            break
    return labels


def adjacent_pairs(labels, neighbors, n_clusters):
    """Pairs ``(a, b)``, ``a < b``, of segments that are image neighbors somewhere."""
    touch = np.zeros((n_clusters, n_clusters), dtype=bool)
    touch[np.repeat(labels, neighbors.shape[1]), labels[neighbors].ravel()] = True
    touch |= touch.T
    return [(a, b) for a in range(n_clusters) for b in range(a + 1, n_clusters) if touch[a, b]]


def local_coordinates(rows, dim):
    """``rows`` in their own leading principal directions (``2 * dim + _LOCAL_MARGIN``)."""
    u, s, _ = np.linalg.svd(rows, full_matrices=False)
    width = min(2 * dim + _LOCAL_MARGIN, s.size)
    return u[:, :width] * s[:width]


def two_subspaces(coords, starts, dim, *, n_iter=15):
    """Two-subspace k-subspaces from every start at once.

    ``starts`` is a boolean array of shape (n_starts, n_rows), true for the
    second side. Returns the final sides and each start's residual (in
    ``coords``); a start that leaves a side with ``dim + 1`` rows or fewer
    costs ``inf``.
    """
    sides = starts.copy()
    squared = np.einsum("ij,ij->i", coords, coords)
    scatters, values = _side_scatters(coords, sides), None
    for _ in range(n_iter):
        values, vectors = np.linalg.eigh(scatters)
        projected = coords @ vectors[..., -dim:]  # (n_starts, 2, n_rows, dim)
        distances = squared - np.einsum("bsnd,bsnd->bsn", projected, projected)
        new = distances[:, 1] < distances[:, 0]
        if np.array_equal(new, sides):
            break  # values are those of the final sides
        sides = new
        scatters, values = _side_scatters(coords, sides), None
    if values is None:
        values = np.linalg.eigvalsh(scatters)
    top = values[..., -dim:].sum(axis=-1)
    costs = (np.stack([~sides, sides], axis=1) @ squared - top).sum(axis=1)
    small = np.minimum(sides.sum(axis=1), (~sides).sum(axis=1)) <= dim + 1
    costs[small] = np.inf
    return sides, costs


def _side_scatters(coords, sides):
    """``coords.T @ coords`` over each side of each start: shape (n_starts, 2, width, width)."""
    weights = np.stack([~sides, sides], axis=1).astype(coords.dtype)
    return np.swapaxes(weights[..., None] * coords, -1, -2) @ coords


def resplit_pairs(rows, labels, n_clusters, dim, neighbors, positions):
    """Move the boundary of each adjacent pair where two subspaces fit best.

    The starts are today's boundary and straight cuts across the line
    joining the two parts' image centers. A pair's new boundary is kept
    when both parts' residuals together drop.
    """
    labels = labels.copy()
    for a, b in adjacent_pairs(labels, neighbors, n_clusters):
        in_a, in_b = np.flatnonzero(labels == a), np.flatnonzero(labels == b)
        if in_a.size == 0 or in_b.size == 0:
            continue
        union = np.concatenate([in_a, in_b])
        axis = positions[in_b].mean(axis=0) - positions[in_a].mean(axis=0)
        along = positions[union] @ axis
        starts = np.vstack(
            [np.arange(union.size) >= in_a.size, along[None, :] > np.quantile(along, _CUT_QUANTILES)[:, None]]
        )
        sides, costs = two_subspaces(local_coordinates(rows[union], dim), starts, dim)
        best = int(np.argmin(costs))
        if (best == 0 and np.array_equal(sides[0], starts[0])) or not np.isfinite(costs[best]):
            continue
        side_b = sides[best]
        if np.mean(side_b[: in_a.size]) > 0.5:  # keep each label on most of its old rows
            side_b = ~side_b
        now = segment_residual(rows[in_a], dim) + segment_residual(rows[in_b], dim)
        new = segment_residual(rows[union[~side_b]], dim) + segment_residual(rows[union[side_b]], dim)
        if new < now * (1 - _MIN_GAIN):
            labels[union[~side_b]] = a
            labels[union[side_b]] = b
    return labels


def best_split(rows, positions, dim, rng):
    """The best two-subspace split of one segment: (residual, sides) or None.

    Starts: cuts across both image axes of the segment, and pairs of
    far-apart seed rows, each side first the seed's nearest members.
    """
    n = rows.shape[0]
    centred = positions - positions.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]
    starts = [centred @ axis > np.quantile(centred @ axis, q) for axis in axes for q in _SPLIT_QUANTILES]
    seed_size = min(n // 2, 2 * dim + 2)
    coords = local_coordinates(rows, dim)
    for _ in range(_SEEDED_SPLITS):
        first = rng.randint(n)
        from_first = _squared_gaps(centred, first)
        second = int(np.argmax(from_first * rng.uniform(0.5, 1.0, n)))
        # Each row starts on the side whose seed subspace (fitted to the
        # seed's nearest members) it fits better.
        bases = [
            np.linalg.svd(coords[np.argsort(gaps)[:seed_size]], full_matrices=False)[2][:dim].T
            for gaps in (from_first, _squared_gaps(centred, second))
        ]
        near = distances_to_subspaces(coords, bases)
        starts.append(near[:, 1] < near[:, 0])
    sides, costs = two_subspaces(coords, np.array(starts), dim)
    best = int(np.argmin(costs))
    if not np.isfinite(costs[best]):
        return None
    split = sides[best]
    return segment_residual(rows[~split], dim) + segment_residual(rows[split], dim), split


def _squared_gaps(points, row):
    """Squared image distance of every point to point ``row``."""
    gaps = points - points[row]
    return np.einsum("ij,ij->i", gaps, gaps)


def merge_and_split(rows, labels, n_clusters, dim, neighbors, positions, rng):
    """Merge one adjacent pair and split another segment in two, if that lowers the residual.

    Each candidate (by the merge's cost less the split's gain) is refitted
    by k-subspaces; the best refit replaces the labels when it beats them.
    """
    own = np.array([segment_residual(rows[labels == k], dim) for k in range(n_clusters)])
    splits = {}
    for k in range(n_clusters):
        members = np.flatnonzero(labels == k)
        if members.size >= 2 * (dim + 2):
            found = best_split(rows[members], positions[members], dim, rng)
            if found is not None:
                splits[k] = (own[k] - found[0], members[found[1]])
    merges = {
        (a, b): segment_residual(rows[(labels == a) | (labels == b)], dim) - own[a] - own[b]
        for a, b in adjacent_pairs(labels, neighbors, n_clusters)
    }
    candidates = sorted(
        (merges[pair] - splits[k][0], pair, k) for pair in merges for k in splits if k not in pair
    )[:_TOP_CANDIDATES]
    current = own.sum()
    best = (current * (1 - _MIN_GAIN), labels)
    for _, (a, b), k in candidates:
        moved = labels.copy()
        moved[moved == b] = a
        moved[splits[k][1]] = b
        moved, _ = k_subspaces(rows, moved, n_clusters, dim, max_iter=10)
        residual = total_residual(rows, moved, n_clusters, dim)
        if residual < best[0]:
            best = (residual, moved)
    return best[1]
