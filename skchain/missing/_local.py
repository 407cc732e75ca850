"""Fill unobserved frames from each trajectory's neighbors in the image.

Under an affine camera the trajectories of a rigid part lie in a
3-dimensional affine subspace (4-dimensional linear, with translation), and
points near each other in the image mostly belong to the same part. So a
trajectory's unobserved frames can be read off the affine subspace of its
image neighbors, at the coefficients that fit its observed frames: the
segmentation's own local-subspace model, fitted to what was seen. The
neighbors' gaps are filled the same way, so the fills are refined
together, a few rounds of expectation-maximisation of local models.
"""

from numbers import Integral

import numpy as np

from ..utils import NOISE_VARIANCE_FLOOR, blocks

# Local affine model: a mean and 3 directions (a rigid part's affine hull).
_AFFINE_DIM = 3

# Two trajectories seen together in fewer frames than this are not compared.
_MIN_OVERLAP = 4

# Entries of a block of rows' neighborhood temporaries in complete_locally
# (16 MiB of float64): 10,000 tracks of 100 frames at once would make
# (P, k, F, 2) arrays of 256 MB each. In such blocks the rounds run twice as fast as in one
# (they stay nearer the cache), and the loop over blocks costs nothing.
_FILL_BLOCK_ENTRIES = 2**21


def _overlap_factors(points, observed):
    """The two sides of the overlap distances' one product, and the frame counts.

    ``sum_f m_if m_jf |p_if - p_jf|^2 = [s_i, m_i, x_i, y_i] . [m_j, s_j,
    -2 x_j, -2 y_j]`` over the frames (``m`` observed, ``s`` the squared
    norms of the points, zero where unobserved): ``left @ right.T``. The
    counts are ``m`` in single precision, where small integers are exact at
    half the cost.
    """
    m = observed.astype(float)
    p = np.where(observed[..., None], points, 0.0)
    squares = np.sum(p**2, axis=2)
    left = np.hstack([squares, m, p[..., 0], p[..., 1]])
    right = np.hstack([m, squares, -2 * p[..., 0], -2 * p[..., 1]])
    return left, right, m.astype(np.float32)


def _mean_squares(left, counts, right_t, counts_t, min_overlap):
    """Mean square distances of ``left``'s tracks to ``right_t``'s over their common frames.

    Pairs seen together in fewer than ``min_overlap`` frames (or in none)
    are infinitely far apart.
    """
    distances = left @ right_t
    common = counts @ counts_t
    np.maximum(distances, 0.0, out=distances)
    with np.errstate(divide="ignore", invalid="ignore"):
        distances /= common
    distances[common < max(min_overlap, 1)] = np.inf
    return distances


def overlap_distances(points, observed, min_overlap=_MIN_OVERLAP):
    """Root-mean-square image distance of every pair over the frames both are seen.

    Parameters
    ----------
    points : ndarray of shape (n_trajectories, n_frames, 2)
        Image points, any value where unobserved.
    observed : ndarray of bool, shape (n_trajectories, n_frames)
    min_overlap : int
        Pairs seen together in fewer frames are infinitely far apart.

    Returns
    -------
    distances : ndarray of shape (n_trajectories, n_trajectories)
        Infinite on the diagonal.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing import overlap_distances
    >>> points = np.zeros((2, 5, 2)); points[1] += [3.0, 4.0]
    >>> observed = np.ones((2, 5), dtype=bool)
    >>> overlap_distances(points, observed)
    array([[inf,  5.],
           [ 5., inf]])
    """
    left, right, counts = _overlap_factors(points, observed)
    distances = np.sqrt(_mean_squares(left, counts, right.T, counts.T, min_overlap))
    np.fill_diagonal(distances, np.inf)
    return distances


# Rows of the overlap distances computed at a time when only each track's
# nearest neighbors are kept: memory grows with this times the number of
# tracks, never with its square.
_BLOCK = 512


def overlap_neighbors(
    points, observed, n_neighbors, min_overlap=_MIN_OVERLAP, *, queries=None, candidates=None
):
    """Each track's ``n_neighbors`` nearest tracks by :func:`overlap_distances`.

    The distances are computed a block of rows at a time, so that tens of
    thousands of tracks never need their square matrix.

    Parameters
    ----------
    points : ndarray of shape (n_trajectories, n_frames, 2)
    observed : ndarray of bool, shape (n_trajectories, n_frames)
    n_neighbors : int
        At most the number of candidates (less one when the queries are
        among them).
    min_overlap : int
        Pairs seen together in fewer frames are infinitely far apart (and
        come last, in no particular order).
    queries, candidates : ndarray of int, default=None
        The tracks whose neighbors are sought, and the distinct tracks
        they may be (all by default). A track comes last among its own
        candidates, with the pairs too short to compare, so it is its own
        neighbor only when fewer than ``n_neighbors`` others overlap it.

    Returns
    -------
    neighbors : ndarray of int, shape (n_queries, n_neighbors)
        Indices into all the tracks.
    distances : ndarray of shape (n_queries, n_neighbors)
        Their root-mean-square image distances over the common frames.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.missing._local import overlap_neighbors
    >>> points = np.zeros((3, 5, 2)); points[1] += 1.0; points[2] += 5.0
    >>> overlap_neighbors(points, np.ones((3, 5), dtype=bool), 1)[0].ravel().tolist()
    [1, 0, 1]
    """
    everyone = np.arange(len(points))
    queries = everyone if queries is None else np.asarray(queries)
    candidates = everyone if candidates is None else np.asarray(candidates)
    left, right, counts = _overlap_factors(points, observed)
    right_t, counts_t = right[candidates].T, counts[candidates].T
    # Where each query sits among the candidates (-1: not there), so that
    # a track is kept from being its own neighbor without a block-sized mask.
    position = np.full(len(points), -1)
    position[candidates] = np.arange(len(candidates))
    neighbors = np.empty((len(queries), n_neighbors), dtype=np.intp)
    nearest = np.empty((len(queries), n_neighbors))
    for start in range(0, len(queries), _BLOCK):
        rows = queries[start : start + _BLOCK]
        distances = _mean_squares(left[rows], counts[rows], right_t, counts_t, min_overlap)
        among = np.flatnonzero(position[rows] >= 0)
        distances[among, position[rows[among]]] = np.inf
        order = np.argpartition(distances, n_neighbors - 1, axis=1)[:, :n_neighbors]
        neighbors[start : start + len(rows)] = candidates[order]
        nearest[start : start + len(rows)] = np.sqrt(np.take_along_axis(distances, order, axis=1))
    return neighbors, nearest


def _hold_nearest(points, observed):
    """Each unobserved frame takes the track's value at its nearest observed frame."""
    n_frames = observed.shape[1]
    frames = np.arange(n_frames)
    # Index of the last observed frame at or before f, and the next at or after.
    before = np.maximum.accumulate(np.where(observed, frames, -1), axis=1)
    after = np.minimum.accumulate(np.where(observed, frames, n_frames)[:, ::-1], axis=1)[:, ::-1]
    use_after = (before < 0) | ((after < n_frames) & (after - frames < frames - before))
    source = np.where(use_after, np.minimum(after, n_frames - 1), np.maximum(before, 0))
    return np.take_along_axis(points, source[..., None], axis=1)


def _initial_fill(points, observed, neighbors):
    """Neighbors' motion, shifted by their mean offset over the common frames (in blocks of rows)."""
    filled = np.empty_like(points)
    for rows in blocks(len(points), neighbors.shape[1] * points[0].size, max_entries=_FILL_BLOCK_ENTRIES):
        filled[rows] = _block_fill(points, observed, neighbors, rows)
    return filled


def _block_fill(points, observed, neighbors, rows):
    """:func:`_initial_fill` of the tracks ``rows``; their neighbors may be any track."""
    own, own_observed, near = points[rows], observed[rows], neighbors[rows]
    m = observed[near]  # (rows, k, F)
    both = m & own_observed[:, None, :]
    shift = np.sum(np.where(both[..., None], own[:, None] - points[near], 0.0), axis=2)
    shift /= np.maximum(both.sum(axis=2), 1)[..., None]
    moved = points[near] + shift[:, :, None]  # (rows, k, F, 2)
    seen = m.sum(axis=1)
    guess = np.sum(np.where(m[..., None], moved, 0.0), axis=1) / np.maximum(seen, 1)[..., None]
    guess = np.where((seen > 0)[..., None], guess, _hold_nearest(own, own_observed))
    return np.where(own_observed[..., None], own, guess)


def _local_models(local, dim):
    """Mean and ``dim`` leading directions of each neighborhood, from its small Gram matrix.

    Parameters
    ----------
    local : ndarray of shape (n_trajectories, n_neighbors, n_features)
        Each trajectory's neighbors.

    Returns
    -------
    mean : ndarray of shape (n_trajectories, n_features)
    energies : ndarray of shape (n_trajectories, dim + 1)
        The squared singular values of the centered neighbors along the
        ``dim`` directions, then the energy left beyond them.
    directions : ndarray of shape (n_trajectories, dim, n_features)
        Unit rows, orthonormal along every direction of energy above the
        Gram matrix's rounding.
    """
    mean = local.mean(axis=1)
    centered = local - mean[:, None]
    # The eigenvectors of the neighbors' n_neighbors x n_neighbors Gram
    # matrix give the directions at a fraction of the cost of a batched SVD.
    # Energies below the Gram matrix's rounding are lost (a direction there
    # is arbitrary), but the noise floor, far above them, shrinks its
    # coefficient away.
    gram = centered @ centered.transpose(0, 2, 1)
    eigenvalues, eigenvectors = np.linalg.eigh(gram)
    leading = eigenvalues[:, ::-1][:, :dim]
    directions = np.einsum("pkd,pkc->pdc", eigenvectors[:, :, ::-1][:, :, :dim], centered)
    norms = np.linalg.norm(directions, axis=2, keepdims=True)
    # Coinciding neighbors (no spread at all) give zero directions, which
    # stay zero: the shrinkage then takes the fill to the neighbors' mean.
    directions /= np.maximum(norms, np.finfo(float).tiny)
    rest = np.trace(gram, axis1=1, axis2=2) - leading.sum(axis=1)
    energies = np.column_stack([np.maximum(leading, 0.0), np.maximum(rest, 0.0)])
    return mean, energies, directions


def complete_locally(X, observed, *, n_neighbors=16, n_iter=5):
    """Fill every unobserved frame from the affine subspace of image neighbors.

    Parameters
    ----------
    X : ndarray of shape (n_trajectories, 2 * n_frames)
        Trajectories, ``NaN`` where unobserved.
    observed : ndarray of bool, shape (n_trajectories, n_frames)
        From :func:`observed_frames`.
    n_neighbors : int, default=16
        Image neighbors whose affine subspace fills a trajectory (the
        nearest over the frames both are seen; at least 4 for a 3-D affine
        hull). More neighbors average the noise out of the local model but
        mix parts near links, which the shrinkage keeps from spreading;
        measured on the synthetic person with 30% of the entries lost (20
        seeds, exact chains with 8 / 16 neighbors): tracks lost at 1 px
        18 / 19, at 6.4 px 14 / 17 (12, 20 and 24 neighbors: 16, 15, 16);
        occlusion at 1 px 7 / 14, at 6.4 px 15 / 16.
    n_iter : int, default=5
        Rounds of refitting every local subspace to the current fills. More
        rounds do not help: near a link a neighborhood mixes two parts,
        and its fills feed each other's models until they drift (measured
        on the synthetic person at 0.5 px: the worst part's fill error is
        5.7 px after 5 rounds, 30 px after 15).

    Returns
    -------
    completed : ndarray of shape (n_trajectories, 2 * n_frames)
        Observed entries unchanged, the others filled.

    Raises
    ------
    ValueError
        If ``n_neighbors`` is not a positive int or ``n_iter`` a
        non-negative one.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.datasets import make_articulated
    >>> from skchain.missing import complete_locally
    >>> scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    >>> truth = make_articulated("arm", random_state=0).X
    >>> filled = complete_locally(scene.X, scene.observed)
    >>> bool(np.sqrt(np.mean((filled - truth) ** 2)) < 0.01 * scene.extent)
    True
    """
    for name, value, least in (("n_neighbors", n_neighbors, 1), ("n_iter", n_iter, 0)):
        if not isinstance(value, Integral) or isinstance(value, bool) or value < least:
            raise ValueError(f"{name} must be an int of at least {least}, got {value!r}.")
    n_tracks, n_frames = observed.shape
    points = np.where(observed[..., None], X.reshape(n_tracks, n_frames, 2), 0.0)
    if observed.all():
        return points.reshape(n_tracks, -1)
    k = int(min(n_neighbors, n_tracks - 1))
    neighbors = overlap_neighbors(points, observed, k)[0]
    filled = _initial_fill(points, observed, neighbors).reshape(n_tracks, -1)
    weights = np.repeat(observed, 2, axis=1).astype(float)
    values = points.reshape(n_tracks, -1)
    dim = min(_AFFINE_DIM, k - 1)
    # Each round refits every neighborhood to the previous round's fill,
    # each row on its own, so blocks of rows (_FILL_BLOCK_ENTRIES) give the
    # same fill.
    row_blocks = blocks(n_tracks, 2 * k * values.shape[1], max_entries=_FILL_BLOCK_ENTRIES)
    for _ in range(n_iter):
        refilled = np.empty_like(filled)
        for rows in row_blocks:
            refilled[rows] = _local_refill(filled, neighbors[rows], values[rows], weights[rows], dim, k)
        filled = refilled
    return filled


def _local_refill(filled, neighbors, values, weights, dim, k):
    """One round's fill of some tracks from their ``neighbors``' local affine model in ``filled``."""
    mean, energies, directions = _local_models(filled[neighbors], dim)
    # Probabilistic PCA of the neighbors: a direction's coefficient is
    # shrunk by how weak it is against the noise left beyond the model,
    # so a trajectory that does not fit (another part's, near a link)
    # cannot be extrapolated far along a direction made of noise.
    variance = energies[:, :dim] / k
    noise = energies[:, dim] / (k * max(values.shape[1] - dim, 1))
    # With one neighbor (two tracks in all) there is no direction to fit
    # (dim 0): the fill is that neighbor's track.
    floor = NOISE_VARIANCE_FLOOR * variance[:, 0] if dim else 0.0
    noise = np.maximum(noise, floor) + 1e-300
    weighted = directions * weights[:, None, :]
    gram = weighted @ directions.transpose(0, 2, 1)
    # Neighbors that coincide (exact duplicates, a still scene) have no
    # spread at all: their directions carry nothing, and the shrinkage
    # is made total, but finite, so the fill is their mean.
    shrinkage = np.minimum(noise[:, None] / np.maximum(variance, np.finfo(float).tiny), 1e300)
    gram += shrinkage[..., None] * np.eye(dim)
    target = np.einsum("pdc,pc->pd", weighted, values - mean)
    coefficients = np.linalg.solve(gram, target[..., None])[..., 0]
    model = mean + np.einsum("pd,pdc->pc", coefficients, directions)
    return np.where(weights > 0, values, model)
