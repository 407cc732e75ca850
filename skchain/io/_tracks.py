"""Track files: long CSV, ``.npz``, ``.npy``, wide CSV and the Hopkins ``.mat``.

In memory a trajectory matrix ``X`` has one row per track and columns
``x_1, y_1, x_2, y_2, ...``, ``NaN`` where a track was not observed. On
disk:

- **long CSV** (``.csv`` with a header ``track_id,frame,x,y``): one line per
  observation, what trackers write; tracks may start late and end early;
- **wide CSV** (``.csv`` without that header, or ``.txt``): the matrix
  itself, one track per line;
- ``.npz``: arrays ``X`` and, optionally, ``labels`` and ``track_ids``;
- ``.npy``: the matrix;
- a Hopkins 155 ``*_truth.mat`` (or its folder): tracks and true labels.
"""

import csv
from pathlib import Path

import numpy as np
from sklearn.utils import Bunch

from ..datasets import load_hopkins_sequence

LONG_HEADER = ("track_id", "frame", "x", "y")


def read_tracks(path):
    """Read a track file into a trajectory matrix.

    Parameters
    ----------
    path : str or path-like
        A long or wide ``.csv``, a ``.txt``, ``.npy`` or ``.npz`` file, or a
        Hopkins 155 ``*_truth.mat`` or sequence folder.

    Returns
    -------
    tracks : :class:`~sklearn.utils.Bunch`
        ``X`` (n_tracks, 2 * n_frames) with ``NaN`` for missing frames;
        ``track_ids`` (n_tracks,); ``first_frame`` (n_tracks,), each track's
        first observed frame (0-based, -1 if never observed); ``labels``,
        true labels when the file has them, else None; ``name``.

    Raises
    ------
    ValueError
        If the file is missing, of an unknown kind, or malformed.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from skchain.io import read_tracks, write_tracks
    >>> X = np.array([[0.0, 1.0, 2.0, 3.0], [5.0, 5.0, np.nan, np.nan]])
    >>> path = os.path.join(tempfile.mkdtemp(), "tracks.csv")
    >>> write_tracks(path, X)
    >>> tracks = read_tracks(path)
    >>> tracks.X.shape, tracks.first_frame.tolist()
    ((2, 4), [0, 0])
    """
    path = Path(path)
    if not path.exists():
        raise ValueError(f"No such file or folder: {path}.")
    if path.is_dir() or path.name.endswith(".mat"):
        sequence = load_hopkins_sequence(path)
        return _bunch(sequence.X, sequence.name, labels=sequence.labels)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        return _bunch(_matrix(np.load(path), path), path.name)
    if suffix == ".npz":
        with np.load(path) as archive:
            if "X" not in archive:
                raise ValueError(f"{path} holds no array named 'X' (it has {sorted(archive)}).")
            labels = archive["labels"] if "labels" in archive else None
            ids = archive["track_ids"] if "track_ids" in archive else None
            return _bunch(_matrix(archive["X"], path), path.name, labels=labels, track_ids=ids)
    if suffix in (".csv", ".txt"):
        if suffix == ".csv" and _has_long_header(path):
            return _read_long_csv(path)
        delimiter = "," if suffix == ".csv" else None
        try:
            X = np.loadtxt(path, delimiter=delimiter, ndmin=2)
        except ValueError as exc:
            raise ValueError(f"Cannot read {path} as a matrix of numbers: {exc}") from exc
        return _bunch(_matrix(X, path), path.name)
    raise ValueError(
        f"Cannot read {path}: expected a .csv (long: track_id,frame,x,y; or wide), "
        f".txt, .npy or .npz file, or a Hopkins 155 *_truth.mat or sequence folder."
    )


def write_tracks(path, X, *, labels=None, track_ids=None):
    """Write a trajectory matrix as a long CSV, ``.npz``, ``.npy`` or Hopkins ``.mat``.

    Parameters
    ----------
    path : str or path-like
        ``.csv`` writes the long format (``track_id,frame,x,y``, observed
        frames only); ``.npz`` the arrays ``X``, ``labels`` and
        ``track_ids``; ``.npy`` the matrix; ``.mat`` the Hopkins 155 layout
        (``x`` and ``y``: 3 x n_tracks x n_frames homogeneous points, ``s``:
        labels from 1, ``points``, ``frames``), complete tracks only.
    X : array-like of shape (n_tracks, 2 * n_frames)
    labels : array-like of shape (n_tracks,), default=None
    track_ids : array-like of shape (n_tracks,), default=None
        Defaults to 0, 1, 2, ...
    """
    path = Path(path)
    X = _matrix(np.asarray(X, dtype=float), path)
    ids = np.arange(len(X)) if track_ids is None else np.asarray(track_ids)
    if len(ids) != len(X) or (labels is not None and len(labels) != len(X)):
        raise ValueError("labels and track_ids need one entry per row of X.")
    suffix = path.suffix.lower()
    if suffix == ".csv":
        points = X.reshape(len(X), -1, 2)
        with open(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(LONG_HEADER)
            for row, track in enumerate(ids):
                for frame in np.flatnonzero(~np.isnan(points[row]).any(axis=1)):
                    x, y = points[row, frame]
                    writer.writerow([track, frame, repr(float(x)), repr(float(y))])
    elif suffix == ".npz":
        arrays = {"X": X, "track_ids": ids}
        if labels is not None:
            arrays["labels"] = np.asarray(labels)
        np.savez(path, **arrays)
    elif suffix == ".npy":
        np.save(path, X)
    elif suffix == ".mat":
        _write_hopkins(path, X, labels)
    else:
        raise ValueError(f"Cannot write {path}: use a .csv, .npz, .npy or .mat name.")


def _write_hopkins(path, X, labels):
    from scipy.io import savemat

    if np.isnan(X).any():
        raise ValueError("The Hopkins .mat layout has no missing frames: keep complete tracks.")
    points = X.reshape(len(X), -1, 2).transpose(2, 0, 1)  # (2, P, F)
    homogeneous = np.concatenate([points, np.ones((1, *points.shape[1:]))])
    labels = np.zeros(len(X), dtype=int) if labels is None else np.asarray(labels)
    savemat(path, {
        "x": homogeneous, "y": homogeneous, "s": (labels + 1).reshape(-1, 1).astype(float),
        "points": float(len(X)), "frames": float(points.shape[2]),
    })


def _has_long_header(path):
    with open(path, newline="") as handle:
        first = handle.readline()
    return tuple(cell.strip().lower() for cell in first.split(",")) == LONG_HEADER


def _read_long_csv(path):
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as exc:
        raise ValueError(f"Cannot read {path} as track_id,frame,x,y lines: {exc}") from exc
    if table.shape[1] != 4 or table.shape[0] == 0:
        raise ValueError(f"{path} must have four columns track_id,frame,x,y and at least one line.")
    frames = table[:, 1]
    if np.any(frames < 0) or np.any(frames != np.round(frames)):
        raise ValueError(f"{path}: frame numbers must be integers >= 0.")
    ids, rows = np.unique(table[:, 0], return_inverse=True)
    frames = frames.astype(int)
    X = np.full((ids.size, frames.max() + 1, 2), np.nan)
    if np.unique(rows * (frames.max() + 1) + frames).size != len(table):
        raise ValueError(f"{path}: a track has two lines for the same frame.")
    X[rows, frames] = table[:, 2:]
    ids = ids.astype(int) if np.all(ids == np.round(ids)) else ids
    return _bunch(X.reshape(ids.size, -1), path.name, track_ids=ids)


def _matrix(X, path):
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] % 2:
        raise ValueError(
            f"{path}: expected a matrix with an x and a y column per frame "
            f"(an even number of columns), got shape {X.shape}."
        )
    return X


def _bunch(X, name, *, labels=None, track_ids=None):
    seen = ~np.isnan(X.reshape(len(X), -1, 2)).any(axis=2)
    first = np.where(seen.any(axis=1), seen.argmax(axis=1), -1)
    return Bunch(
        X=X,
        labels=None if labels is None else np.asarray(labels),
        track_ids=np.arange(len(X)) if track_ids is None else np.asarray(track_ids),
        first_frame=first,
        name=str(name),
    )
