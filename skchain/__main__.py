"""Command line: segment trajectories into motions.

``python -m skchain`` segments a built-in synthetic scene (three rigid
bodies before an affine camera) and prints how well it did. Give a file of
trajectories (``.npy`` or ``.csv``, one trajectory per row, columns
``x_1, y_1, x_2, y_2, ...``) or a Hopkins 155 sequence folder to segment
your own data.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from . import LocalSubspaceClustering, __version__
from .datasets import load_hopkins_sequence, make_rigid_motions
from .metrics import segmentation_error


def _load(path):
    path = Path(path)
    if path.is_dir() or path.name.endswith("_truth.mat"):
        sequence = load_hopkins_sequence(path)
        return sequence.X, sequence.labels, sequence.name
    if path.suffix == ".npy":
        return np.load(path), None, path.name
    if path.suffix in (".csv", ".txt"):
        return np.loadtxt(path, delimiter="," if path.suffix == ".csv" else None, ndmin=2), None, path.name
    raise ValueError(
        f"Cannot read {path}: expected a .npy or .csv file of trajectories "
        f"or a Hopkins 155 sequence folder."
    )


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="skchain", description=__doc__.split("\n\n")[0].split(": ", 1)[1]
    )
    parser.add_argument("input", nargs="?", help="trajectories (.npy, .csv) or a Hopkins 155 sequence folder; default: a built-in scene")
    parser.add_argument("-k", "--n-clusters", type=int, help="number of motions (default: 3 for the built-in scene, the truth for Hopkins)")
    parser.add_argument("--random-state", type=int, default=0)
    parser.add_argument("-o", "--output", help="write the labels, one per line, to this file")
    parser.add_argument("--version", action="version", version=f"skchain {__version__}")
    args = parser.parse_args(argv)

    try:
        if args.input is None:
            X, truth = make_rigid_motions(n_motions=3, random_state=args.random_state)
            name = "built-in scene: 3 rigid bodies, 150 trajectories, 30 frames, 0.5 px noise"
        else:
            X, truth, name = _load(args.input)
        n_clusters = args.n_clusters or (int(truth.max()) + 1 if truth is not None else None)
        if n_clusters is None:
            raise ValueError("pass the number of motions with --n-clusters")
        start = time.perf_counter()
        model = LocalSubspaceClustering(n_clusters, random_state=args.random_state).fit(X)
        seconds = time.perf_counter() - start
    except ValueError as exc:
        print(f"skchain: error: {exc}", file=sys.stderr)
        return 2

    print(f"skchain {__version__}: {name}")
    print(f"{X.shape[0]} trajectories over {X.shape[1] // 2} frames -> {n_clusters} motions in {seconds:.3f} s (rank {model.rank_})")
    sizes = np.bincount(model.labels_, minlength=n_clusters)
    for k, size in enumerate(sizes):
        print(f"  motion {k}: {size} trajectories")
    if truth is not None:
        print(f"misclassification against the ground truth: {100 * segmentation_error(truth, model.labels_):.2f} %")
    if args.output:
        np.savetxt(args.output, model.labels_, fmt="%d")
        print(f"labels written to {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
