"""Local Subspace Affinity summed over sliding windows of frames.

An affine camera's motion subspace holds over a few frames of a
perspective clip even where it fails over the whole clip (a camera driving
through a deep street: KT3DMoSeg's clips leave a median of 1.96 px of
affine residual over 10-20 frames, 0.49 px over 5). A track born or lost
mid-clip is also complete over the windows it spans. So the affinity of
two tracks is summed over the windows where both are seen in every frame,
at several lengths: short windows reach short tracks, long ones separate
motions that differ only slowly.
"""

import numpy as np
import scipy.sparse as sp

from ..missing import observed_frames

# Each length slides by this share of itself: windows overlap, so a track
# meets its neighbours in several, and there are about 4 F / L of them.
WINDOW_STRIDE_SHARE = 0.25

# Tracks in no window join a segment through windows down to this many
# frames (6 coordinates, where a rigid motion's 4 dimensions still leave
# room to tell motions apart). On KT3DMoSeg's tuning half with window=8,
# 3 did best of 3-6 frames (13.6% misclassified, 16.0% at 6).
SHORTEST_WINDOW = 3


# window="auto": the shortest windows, in frames. Chosen on KT3DMoSeg's
# tuning half (6-10 did about as well; docs/benchmarks.rst).
AUTO_WINDOW = 8

# window="auto" slides windows when at least this share of the unobserved
# entries lie before a track's first observed frame or after its last:
# tracks born and lost, as a tracker's are. Gaps inside tracks (entries
# lost at random, occlusions that end) leave few tracks seen through a
# whole window, and the whole clip serves them better.
BORN_AND_LOST_SHARE = 0.5

# ... and at least this share of the seen tracks' entries is unobserved: a
# few tracks found late are labelled on their frames by the whole clip's
# segments, at a tenth of the windows' cost or less.
AUTO_MISSING_SHARE = 0.1


def auto_window(X):
    """The ``window`` that ``window="auto"`` stands for on ``X``: ``AUTO_WINDOW`` or None.

    Windows of ``AUTO_WINDOW`` frames when tracks are born and lost
    mid-clip (at least ``AUTO_MISSING_SHARE`` of the entries unobserved,
    and at least ``BORN_AND_LOST_SHARE`` of those outside each track's
    first to last observed frame) and the clip is longer than one window;
    None (the whole clip) for complete rows, rows that are not
    trajectories (an odd number of columns), and gaps inside tracks.
    Tracks never seen are left out.

    Raises
    ------
    ValueError
        From :func:`~skchain.missing.observed_frames`: a frame with an x
        but not a y (or the reverse), or an infinity.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain.cluster._windows import auto_window
    >>> X = np.ones((4, 24))
    >>> print(auto_window(X))
    None
    >>> X[:2, :8] = np.nan  # two tracks found in frame 4
    >>> auto_window(X)
    8
    >>> X = np.ones((4, 24))
    >>> X[:2, 8:16] = np.nan  # two tracks lost in frames 4-7 and found again
    >>> print(auto_window(X))
    None
    """
    if X.shape[1] % 2 or X.shape[1] // 2 <= AUTO_WINDOW:
        return None
    seen = observed_frames(X)
    # A track never seen says nothing about how the tracker loses points.
    seen = seen[seen.any(axis=1)]
    n_missing = seen.size - np.count_nonzero(seen)
    if n_missing == 0 or n_missing < AUTO_MISSING_SHARE * seen.size:
        return None
    # Frames before the first observed one and after the last.
    outside = seen.argmax(axis=1) + seen[:, ::-1].argmax(axis=1)
    return AUTO_WINDOW if outside.sum() >= BORN_AND_LOST_SHARE * n_missing else None


def sliding_windows(n_frames, window):
    """``(start, length)`` of every window: lengths ``window``, twice it, ... and the whole clip.

    Parameters
    ----------
    n_frames : int
    window : int
        Frames of the shortest windows, at most ``n_frames``.

    Returns
    -------
    list of tuple of int

    Examples
    --------
    >>> from skchain.cluster._windows import sliding_windows
    >>> sliding_windows(12, 5)
    [(0, 5), (1, 5), (2, 5), (3, 5), (4, 5), (5, 5), (6, 5), (7, 5), (0, 10), (2, 10), (0, 12)]
    """
    lengths = []
    length = window
    while length < n_frames:
        lengths.append(length)
        length *= 2
    lengths.append(n_frames)
    windows = []
    for length in lengths:
        stride = max(1, int(length * WINDOW_STRIDE_SHARE))
        starts = list(range(0, n_frames - length + 1, stride))
        if starts[-1] != n_frames - length:
            starts.append(n_frames - length)
        windows.extend((start, length) for start in starts)
    return windows


def windowed_affinity(X, windows, window_affinity, min_rows, *, whole_clip=None):
    """The sum of ``window_affinity`` over ``windows``, each over the rows seen in all its frames.

    Without the whole clip's window, a scene whose tracks live a short
    while has no affinity between tracks seen at different times, and the
    spectral step can cut it by time instead of by motion (measured: two
    objects, 300 tracks each living 10 of 30 frames, cut 45% wrong that
    way). With gaps, the whole clip's window therefore takes the tracks
    seen long enough with their gaps filled (``whole_clip``), as the
    whole-clip segmentation does, which ties the times together.

    Parameters
    ----------
    X : ndarray of shape (n_rows, 2 * n_frames)
        ``NaN`` where a point was not observed.
    windows : list of tuple of int
        ``(start, length)`` in frames (:func:`sliding_windows`).
    window_affinity : callable
        ``window_affinity(rows)`` of complete rows gives their affinity
        (dense or sparse, square).
    min_rows : int
        Sliding windows with fewer complete rows are skipped (the whole
        clip's only with fewer than 2).
    whole_clip : tuple or None, default=None
        ``(rows, filled)``: the whole clip's window (``(0, n_frames)``)
        takes these rows, ``filled`` their values with the gaps filled,
        instead of the rows seen in every frame.

    Returns
    -------
    affinity : scipy.sparse.csr_matrix of shape (n_rows, n_rows)
    n_windows : ndarray of int, shape (n_rows,)
        Windows each row took part in.
    """
    n_rows = X.shape[0]
    observed = ~np.isnan(X[:, ::2])
    # Per window, the running count of unobserved frames tells which rows
    # are seen in all of them without slicing the mask again.
    unseen = np.concatenate([np.zeros((n_rows, 1), dtype=int), np.cumsum(~observed, axis=1)], axis=1)
    n_windows = np.zeros(n_rows, dtype=int)
    n_frames = observed.shape[1]
    # Every window's entries are gathered and summed once at the end
    # (coinciding entries add up), not matrix by matrix.
    data, row_index, col_index = [], [], []
    for start, length in windows:
        if whole_clip is not None and length == n_frames:
            rows, values = whole_clip
            # The whole clip always counts: it is the one window that
            # holds every track kept, however few.
            enough = rows.size >= 2
        else:
            rows = np.flatnonzero(unseen[:, start + length] == unseen[:, start])
            values = X[rows, 2 * start : 2 * (start + length)]
            enough = rows.size >= min_rows
        if not enough:
            continue
        affinity = sp.coo_array(window_affinity(values))
        data.append(affinity.data)
        row_index.append(rows[affinity.row])
        col_index.append(rows[affinity.col])
        n_windows[rows] += 1
    if not data:
        return sp.csr_matrix((n_rows, n_rows)), n_windows
    total = sp.coo_matrix(
        (np.concatenate(data), (np.concatenate(row_index), np.concatenate(col_index))), shape=(n_rows, n_rows)
    )
    return total.tocsr(), n_windows


def shorter_windows(n_frames, window):
    """Every window of ``SHORTEST_WINDOW`` to ``window - 1`` frames, at every start."""
    return [
        (start, length)
        for length in range(SHORTEST_WINDOW, min(window, n_frames + 1))
        for start in range(n_frames - length + 1)
    ]


def vote_by_affinity(affinity, labels, voters, n_clusters):
    """Each row's segment by the affinity it shares with ``voters``' segments; -1 where it shares none.

    Parameters
    ----------
    affinity : scipy.sparse matrix of shape (n_rows, n_rows)
    labels : ndarray of int, shape (n_rows,)
        The voters' segments (other rows' are not read).
    voters : ndarray of bool, shape (n_rows,)
    n_clusters : int

    Returns
    -------
    voted : ndarray of int, shape (n_rows,)

    Examples
    --------
    >>> import numpy as np
    >>> import scipy.sparse as sp
    >>> from skchain.cluster._windows import vote_by_affinity
    >>> affinity = sp.csr_array(np.array([[0, 0.9, 0.1, 0], [0.9, 0, 0, 0], [0.1, 0, 0, 0], [0, 0, 0, 0]]))
    >>> vote_by_affinity(affinity, np.array([-1, 0, 1, 1]), np.array([False, True, True, True]), 2)
    array([ 0, -1, -1, -1])
    """
    members = np.zeros((labels.size, n_clusters))
    members[np.flatnonzero(voters), labels[voters]] = 1.0
    votes = affinity @ members
    votes[voters] = 0.0  # voters keep their own segments
    return np.where(votes.max(axis=1) > 0, votes.argmax(axis=1), -1)
