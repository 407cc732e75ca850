"""Command line: the kinematic chain of tracked feature points.

``skchain demo`` (or ``python -m skchain`` with no argument) builds the
chain of a built-in synthetic person (10 parts, 200 tracks over 60 frames,
1 px of noise), prints it and, with matplotlib installed, draws it.
``skchain fit TRACKS`` does the same for a track file (see
:func:`skchain.io.read_tracks`: long or wide CSV, ``.npy``, ``.npz``, a
Hopkins 155 sequence) and writes the labels and chains on request.
``skchain track VIDEO --out tracks.csv`` tracks features through a video
(OpenCV), and ``skchain run VIDEO`` tracks, fits and draws the chain on a
frame.
"""

import argparse
import sys
import time
import warnings

import numpy as np

from . import KinematicChainEstimator, LocalSubspaceClustering, __version__
from .datasets import make_articulated
from .io import read_tracks, write_graphml, write_result
from .metrics import match_labels, segmentation_error

COMMANDS = ("demo", "fit", "track", "run")
DEMO_PICTURE = "skchain_demo.png"


def _builtin(random_state):
    scene = make_articulated("human", noise=1.0, random_state=random_state)
    name = "built-in scene: synthetic person, 10 parts, 200 tracks, 60 frames, 1 px noise"
    return scene.X, scene.labels, name, scene.part_names


def _load(path, complete_only, segment_only):
    tracks = read_tracks(path)
    X, labels = tracks.X, tracks.labels
    gappy = np.isnan(X).any(axis=1)
    if gappy.any() and (complete_only or segment_only):
        if not complete_only:
            raise ValueError(
                f"{int(gappy.sum())} of {len(X)} tracks miss frames, which --segment-only "
                f"(LocalSubspaceClustering) does not take; fit the chain without "
                f"--segment-only, or pass --complete-only to keep the complete tracks."
            )
        X = X[~gappy]
        labels = None if labels is None else labels[~gappy]
        if len(X) < 2:
            raise ValueError("fewer than two tracks are complete; nothing to fit.")
    return X, labels, tracks.name, None


def _print_chains(model, names, say):
    """Print every chain; ``names`` maps fitted labels to part names, or is None."""

    def called(label):
        return f"{label} ({names[label]})" if names and label in names else str(label)

    outliers = int(np.count_nonzero(model.labels_ < 0))
    say(f"{len(model.chains_)} chain(s) over {model.segments_.size} parts; {outliers} outlier tracks")
    for k, chain in enumerate(model.chains_):
        say(f"chain {k}: parts {', '.join(called(n) for n in sorted(chain.nodes))}")
        for a, b, link in sorted(chain.edges(data=True), key=lambda e: e[2][model.split_on_]):
            x, y = link["position"][0]
            say(
                f"  {called(a)} - {called(b)}: {link['type']:5s} angle {link['angle']:.4f} rad, "
                f"hull gap {link['hull_gap']:.1f}, at ({x:.1f}, {y:.1f}) in frame 1"
            )


def _positive_or_auto(cast, noun):
    """An argparse type: ``"auto"``, or a positive ``cast(text)``."""

    def parse(text):
        if text == "auto":
            return text
        try:
            value = cast(text)
        except ValueError:
            value = None
        if value is None or not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive {noun} or 'auto', got {text!r}")
        return value

    return parse


_number_of_parts = _positive_or_auto(int, "integer")
_threshold = _positive_or_auto(float, "number")


def _parser():
    parser = argparse.ArgumentParser(
        prog="skchain",
        description="Kinematic chains of articulated objects from 2-D feature tracks.",
    )
    parser.add_argument("--version", action="version", version=f"skchain {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--random-state", type=int, default=0, help="seed (default: 0)")
    common.add_argument("--quiet", action="store_true", help="print errors only")
    common.add_argument("--plot", metavar="PNG", help="draw the tracks and chains to this picture (needs matplotlib)")

    demo = commands.add_parser(
        "demo", parents=[common], help="the chain of a built-in synthetic person",
        description="Fit the built-in synthetic person, print its chain and draw it "
        f"(to {DEMO_PICTURE} unless --plot says otherwise; needs matplotlib).",
    )
    demo.set_defaults(input=None, n_parts=None, threshold="auto", segment_only=False,
                      out=None, graphml=None, labels=None, complete_only=False)

    fit = commands.add_parser(
        "fit", parents=[common], help="the chain of a track file",
        description="Segment the tracks of a file, reject outliers, build and print the chains.",
    )
    fit.add_argument("input", metavar="TRACKS",
                     help="long CSV (track_id,frame,x,y), wide CSV, .txt, .npy, .npz, or a Hopkins 155 sequence")
    fit.add_argument("-k", "--n-parts", type=_number_of_parts,
                     help="number of parts, or 'auto' (default: the truth for Hopkins files, else auto)")
    fit.add_argument("--threshold", type=_threshold, default="auto",
                     help="split objects where a link's smallest angle exceeds this many radians "
                     "(the paper used 0.1), or 'auto' (default): where the parts' hull gap exceeds 30")
    fit.add_argument("--segment-only", action="store_true", help="only segment the tracks into motions")
    fit.add_argument("--complete-only", action="store_true", help="drop tracks with missing frames")
    fit.add_argument("--out", metavar="JSON", help="write labels and chains (node-link JSON)")
    fit.add_argument("--graphml", metavar="FILE", help="write the chains as GraphML")
    fit.add_argument("-o", "--labels", metavar="TXT", help="write the labels, one per line (-1: outlier)")

    track = commands.add_parser(
        "track", help="track features through a video (needs OpenCV)",
        description="Track corners through a video by pyramidal Lucas-Kanade with "
        "forward-backward checks, re-detecting lost ones; write a long CSV.",
    )
    track.add_argument("video", metavar="VIDEO")
    track.add_argument("--out", metavar="CSV", required=True, help="the tracks, as track_id,frame,x,y lines")
    track.add_argument("--max-features", type=int, default=500)
    track.add_argument("--quiet", action="store_true", help="print errors only")

    run = commands.add_parser(
        "run", parents=[common], help="track a video, fit the chain, draw it on a frame",
        description="Track a video (OpenCV), fit the chain of its tracks (gaps included: "
        "tracks seen in fewer than 8 frames are left out as -1), print it and, with --plot, "
        "draw it over the first frame.",
    )
    run.add_argument("video", metavar="VIDEO")
    run.add_argument("-k", "--n-parts", type=_number_of_parts, help="number of parts, or 'auto' (default)")
    run.add_argument("--threshold", type=_threshold, default="auto")
    run.add_argument("--out", metavar="JSON", help="write labels and chains (node-link JSON)")
    run.add_argument("--complete-only", action="store_true", help="fit only the tracks seen in every frame")
    run.set_defaults(segment_only=False, graphml=None, labels=None, input=None)
    return parser


def main(argv=None):
    """Run the command line; returns the exit status (0, or 2 for bad input)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv:
        argv = ["demo"]
    elif argv[0] not in COMMANDS and not argv[0].startswith("-"):
        argv = ["fit", *argv]  # skchain TRACKS ..., as before subcommands
    args = _parser().parse_args(argv)
    if args.command is None:
        args = _parser().parse_args(["demo", *argv])

    def say(text):
        if not args.quiet:
            print(text)

    if args.command == "track":
        return _track(args, say)
    background = None
    try:
        if args.command == "run":
            X, background, name = _tracked(args, say)
            truth = names = None
        elif args.input is None:
            X, truth, name, names = _builtin(args.random_state)
        else:
            X, truth, name, names = _load(args.input, args.complete_only, args.segment_only)
        n_parts = args.n_parts or (int(truth.max()) + 1 if truth is not None else "auto")
        start = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UserWarning)
            if args.segment_only:
                model = LocalSubspaceClustering(n_parts, random_state=args.random_state).fit(X)
            else:
                model = KinematicChainEstimator(
                    n_parts, threshold=args.threshold, random_state=args.random_state
                ).fit(X)
        for message in dict.fromkeys(str(w.message) for w in caught):
            print(f"skchain: warning: {message}", file=sys.stderr)
        seconds = time.perf_counter() - start
    except ValueError as exc:
        print(f"skchain: error: {exc}", file=sys.stderr)
        return 2

    say(f"skchain {__version__}: {name}")
    found = model.n_clusters_ if args.segment_only else model.segments_.size
    chosen = " (chosen)" if n_parts == "auto" else ""
    say(f"{X.shape[0]} trajectories over {X.shape[1] // 2} frames, {found} parts{chosen}, {seconds:.2f} s")
    if args.segment_only:
        for k, size in enumerate(np.bincount(model.labels_, minlength=found)):
            say(f"  motion {k}: {size} trajectories")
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
        _print_chains(model, named, say)
    if truth is not None:
        kept = model.labels_ >= 0
        error = segmentation_error(truth[kept], model.labels_[kept])
        say(f"misclassification of the kept tracks against the ground truth: {100 * error:.2f} %")
    return _write_outputs(args, X, model, say, background)


def _track(args, say):
    from .io import write_tracks

    try:
        from .tracking import track_features

        tracks = track_features(args.video, max_features=args.max_features, progress=not args.quiet)
        write_tracks(args.out, tracks.X)
    except (ValueError, ImportError) as exc:
        print(f"skchain: error: {exc}", file=sys.stderr)
        return 2
    complete = int(np.count_nonzero(~np.isnan(tracks.X).any(axis=1)))
    say(f"{len(tracks.X)} tracks over {tracks.n_frames} frames ({complete} seen in every frame) "
        f"written to {args.out}")
    return 0


def _tracked(args, say):
    """Tracks of the video (those seen in every frame with --complete-only), its first frame, a name."""
    try:
        from .tracking import read_video, track_features
    except ImportError as exc:
        raise ValueError(str(exc)) from exc
    frames = read_video(args.video)
    tracks = track_features(frames, progress=not args.quiet)
    complete = ~np.isnan(tracks.X).any(axis=1)
    if not args.complete_only:
        say(f"tracked {len(tracks.X)} features ({int(complete.sum())} seen in every frame); "
            f"all are fitted, gaps included")
        return tracks.X, frames[0], args.video
    if np.count_nonzero(complete) < 2:
        raise ValueError(f"fewer than two tracks last all {len(frames)} frames of {args.video}.")
    say(f"tracked {len(tracks.X)} features; {int(complete.sum())} seen in every frame are fitted")
    return tracks.X[complete], frames[0], args.video


def _write_outputs(args, X, model, say, background=None):
    if args.labels:
        np.savetxt(args.labels, model.labels_, fmt="%d")
        say(f"labels written to {args.labels}")
    chains = not args.segment_only
    if args.out and chains:
        write_result(args.out, model)
        say(f"labels and chains written to {args.out}")
    if args.graphml and chains:
        write_graphml(args.graphml, model)
        say(f"chains written to {args.graphml}")
    picture = args.plot or (DEMO_PICTURE if args.command == "demo" else None)
    if picture:
        try:
            _draw(X, model if chains else None, model.labels_, picture, background)
        except ImportError:
            if args.plot:
                print("skchain: error: --plot needs matplotlib: pip install 'skchain[plot]'", file=sys.stderr)
                return 2
            say(f"(install matplotlib, pip install 'skchain[plot]', for a picture in {picture})")
        else:
            say(f"picture written to {picture}")
    return 0


def _draw(X, model, labels, path, background=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import plot_chain, plot_trajectories

    n_panels = 1 if model is None else 1 + len(model.chains_)
    fig, axes = plt.subplots(1, n_panels, figsize=(5 * n_panels, 5), squeeze=False)
    plot_trajectories(X, labels, model=model, frame=0, image=background, ax=axes[0, 0])
    if model is not None:
        for ax, chain in zip(axes[0, 1:], model.chains_):
            plot_chain(chain, ax=ax)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
