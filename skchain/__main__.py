"""Command line: the kinematic chain of tracked feature points.

``python -m skchain`` builds the chain of a built-in synthetic person (10
parts, 200 tracks over 60 frames, 1 px of noise) and prints it. Give a file
of trajectories (``.npy`` or ``.csv``, one trajectory per row, columns
``x_1, y_1, x_2, y_2, ...``) or a Hopkins 155 sequence folder to run on your
own data; ``--segment-only`` stops after the motion segmentation.
"""

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from . import KinematicChainEstimator, LocalSubspaceClustering, __version__
from .datasets import load_hopkins_sequence, make_articulated
from .metrics import match_labels, segmentation_error


def _load(path):
    path = Path(path)
    if not path.exists():
        raise ValueError(f"No such file or folder: {path}.")
    if path.is_dir() or path.name.endswith("_truth.mat"):
        sequence = load_hopkins_sequence(path)
        return sequence.X, sequence.labels, sequence.name, None
    if path.suffix == ".npy":
        return np.load(path), None, path.name, None
    if path.suffix in (".csv", ".txt"):
        delimiter = "," if path.suffix == ".csv" else None
        return np.loadtxt(path, delimiter=delimiter, ndmin=2), None, path.name, None
    raise ValueError(
        f"Cannot read {path}: expected a .npy or .csv file of trajectories "
        f"or a Hopkins 155 sequence folder."
    )


def _builtin(random_state):
    scene = make_articulated("human", noise=1.0, random_state=random_state)
    name = "built-in scene: synthetic person, 10 parts, 200 tracks, 60 frames, 1 px noise"
    return scene.X, scene.labels, name, scene.part_names


def _print_chains(model, names):
    """Print every chain; ``names`` maps fitted labels to part names, or is None."""

    def called(label):
        return f"{label} ({names[label]})" if names and label in names else str(label)

    outliers = int(np.count_nonzero(model.labels_ < 0))
    print(f"{len(model.chains_)} chain(s) over {model.segments_.size} parts; {outliers} outlier tracks")
    for k, chain in enumerate(model.chains_):
        print(f"chain {k}: parts {', '.join(called(n) for n in sorted(chain.nodes))}")
        for a, b, link in sorted(chain.edges(data=True), key=lambda e: e[2]["angle"]):
            x, y = link["position"][0]
            print(
                f"  {called(a)} - {called(b)}: {link['type']:5s} angle {link['angle']:.4f} rad, "
                f"at ({x:.1f}, {y:.1f}) in frame 1"
            )


def _number_of_parts(text):
    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer or 'auto', got {text!r}")
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer or 'auto', got {text!r}")
    return value


def main(argv=None):
    parser = argparse.ArgumentParser(prog="skchain", description=__doc__.split("\n\n")[0].split(": ", 1)[1])
    parser.add_argument(
        "input", nargs="?",
        help="trajectories (.npy, .csv) or a Hopkins 155 sequence folder; default: a built-in scene",
    )
    parser.add_argument(
        "-k", "--n-clusters", type=_number_of_parts,
        help="number of parts, or 'auto' to choose it (default: the truth for the "
        "built-in scene and Hopkins, else auto)",
    )
    parser.add_argument("--segment-only", action="store_true", help="only segment the tracks into motions")
    parser.add_argument("--random-state", type=int, default=0)
    parser.add_argument("-o", "--output", help="write the labels (-1 for outliers), one per line, to this file")
    parser.add_argument("--version", action="version", version=f"skchain {__version__}")
    args = parser.parse_args(argv)

    try:
        if args.input is None:
            X, truth, name, names = _builtin(args.random_state)
        else:
            X, truth, name, names = _load(args.input)
        n_clusters = args.n_clusters or (int(truth.max()) + 1 if truth is not None else "auto")
        start = time.perf_counter()
        if args.segment_only:
            model = LocalSubspaceClustering(n_clusters, random_state=args.random_state).fit(X)
        else:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", UserWarning)
                model = KinematicChainEstimator(n_clusters, random_state=args.random_state).fit(X)
            for warning in caught:
                print(f"skchain: warning: {warning.message}", file=sys.stderr)
        seconds = time.perf_counter() - start
    except ValueError as exc:
        print(f"skchain: error: {exc}", file=sys.stderr)
        return 2

    print(f"skchain {__version__}: {name}")
    n_parts = model.n_clusters_ if args.segment_only else model.segments_.size
    chosen = " (chosen)" if n_clusters == "auto" else ""
    print(f"{X.shape[0]} trajectories over {X.shape[1] // 2} frames, {n_parts} parts{chosen}, {seconds:.2f} s")
    if args.segment_only:
        for k, size in enumerate(np.bincount(model.labels_, minlength=n_parts)):
            print(f"  motion {k}: {size} trajectories")
    else:
        # Fitted labels are numbered arbitrarily: name them after the true
        # part each one matches best.
        named = None
        if truth is not None and names is not None:
            kept = model.labels_ >= 0
            named = {
                fitted: names[true]
                for fitted, true in match_labels(truth[kept], model.labels_[kept]).items()
            }
        _print_chains(model, named)
    if truth is not None:
        kept = model.labels_ >= 0
        error = segmentation_error(truth[kept], model.labels_[kept])
        print(f"misclassification of the kept tracks against the ground truth: {100 * error:.2f} %")
    if args.output:
        np.savetxt(args.output, model.labels_, fmt="%d")
        print(f"labels written to {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
