"""Segmentation and chains on independent scene families, each reported on its own.

Every family (see ``benchmarks/_families.py``) draws its scenes from seeds
that were never used for tuning (from 1000 on): the paper's ``human`` as a
reference, ``humanoid``, ``quadruped``, ``serial``, ``hand``, ``insect``,
``two-objects``, ``non-rigid``, real tracks (``hopkins-articulated``, when
the data are there; ``klt-video``, with OpenCV), and last the held-out
``random`` trees. For each family and setting (noise, missing fraction and
pattern) and estimator it prints one row:

- ``err`` mean / median: misclassification of the true inlier tracks
  (a true inlier called an outlier counts as wrong); ``rej``: the share of
  true inliers called outliers, a part of ``err``;
- ``exact``: scenes whose chains are exactly right, of all scenes; ``F1``
  the chain edges' mean F1, ``types`` the mean share of links typed right;
- ``given``: the same three for the chain stage alone (the true parts given);
- ``auto``: with ``--auto``, scenes where ``n_clusters="auto"`` finds the
  true number of parts;
- ``s/scene``: seconds per fit with the number of parts given;
- ``VE`` and ``bug``: ValueErrors, and any other exception (each printed
  with its traceback; the run goes on).

Means are over the fits that succeeded. Static background tracks are right
as a part of their own (a chain of one node) or as outliers. Real tracks
take no added noise; Hopkins has no chain truth (its chain columns show
``-``).

    python benchmarks/families.py --seeds 5 --noise 0.005
    python benchmarks/families.py --estimator default lsa --families humanoid random --auto
    python benchmarks/families.py --missing 0.3 --patterns klt events mix --json out.json
"""

import argparse
import json
import sys
import time

from _families import FAMILIES, FIRST_SEED, estimator_factory, evaluate, summarize

from skchain.datasets._loss_patterns import MISSING_PATTERNS


def _settings(family, noises, missing, patterns):
    """(noise, missing fraction, pattern) of every row of ``family``."""
    losses = [(0.0, "-")] + [(m, p) for m in missing if m > 0 for p in patterns]
    if 0.0 not in missing:
        losses = losses[1:]
    if not family.takes_noise:
        if family.name == "klt-video":
            return [(None, 0.0, "-")]  # the tracker's own losses only
        return [(None, m, p) for m, p in losses]
    return [(n, m, p) for n in noises for m, p in losses]


def _cell(value, fmt, dash="-"):
    return dash if value is None else format(value, fmt)


def _format_row(family, setting, estimator, row):
    noise, fraction, pattern = setting
    noise_text = "real" if noise is None else f"{100 * noise:.2g}%"
    loss = "complete" if fraction == 0 else f"{100 * fraction:.0f}% {pattern}"
    n = row["scenes"]

    def counted(key):
        return "-" if row[key] is None else f"{row[key]}/{n}"

    auto = "-" if row["auto_right"] is None else f"{row['auto_right']}/{row['auto_scenes']}"
    flag = "  (held out)" if family.held_out else ""
    return (
        f"{family.name:<20} {noise_text:>5} {loss:>12} {estimator:<8} "
        f"{_cell(row['error_mean'] and 100 * row['error_mean'], '6.2f'):>6}% "
        f"{_cell(row['error_median'] and 100 * row['error_median'], '6.2f'):>6}% "
        f"{_cell(row['rejected'] and 100 * row['rejected'], '5.1f'):>5}% "
        f"{counted('exact'):>6} {_cell(row['f1'], '5.2f'):>5} {_cell(row['link_types'], '5.2f'):>5} | "
        f"{counted('given_exact'):>6} {_cell(row['given_f1'], '5.2f'):>5} "
        f"{_cell(row['given_link_types'], '5.2f'):>5} | {auto:>5} "
        f"{_cell(row['seconds'], '7.1f'):>7} {row['value_errors']:>3} {row['bugs']:>3}{flag}"
    )


HEADER = (
    f"{'family':<20} {'noise':>5} {'missing':>12} {'estim.':<8} {'err':>7} {'median':>7} {'rej':>6} "
    f"{'exact':>6} {'F1':>5} {'types':>5} | {'given':>6} {'F1':>5} {'types':>5} | {'auto':>5} "
    f"{'s/scene':>7} {'VE':>3} {'bug':>3}"
)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--families",
        nargs="+",
        default=list(FAMILIES),
        choices=list(FAMILIES),
        metavar="FAMILY",
        help=f"families to run (default: all): {', '.join(FAMILIES)}",
    )
    parser.add_argument("--seeds", type=int, default=5, help="scenes per family and setting (default 5)")
    parser.add_argument(
        "--first-seed",
        type=int,
        default=FIRST_SEED,
        help=f"first seed (default {FIRST_SEED}: seeds never used for tuning)",
    )
    parser.add_argument(
        "--noise",
        type=float,
        nargs="+",
        default=[0.005, 0.01],
        help="noise levels, fractions of the image extent (default 0.005 0.01)",
    )
    parser.add_argument(
        "--missing",
        type=float,
        nargs="+",
        default=[0.0],
        help="fractions of entries lost (default 0: complete tracks)",
    )
    parser.add_argument(
        "--patterns",
        nargs="+",
        default=["tracks"],
        choices=MISSING_PATTERNS,
        help="loss patterns for --missing (default tracks)",
    )
    parser.add_argument(
        "--auto",
        action="store_true",
        help="also fit with n_clusters='auto' and count scenes with the right part count",
    )
    parser.add_argument("--no-given", action="store_true", help="skip the chain stage on the true parts")
    parser.add_argument(
        "--estimator",
        nargs="+",
        default=["default"],
        metavar="SPEC",
        help="'default', 'lsa' (LocalSubspaceClustering, rank estimated, as the "
        "segmenter), 'three-fills', 'part-moves' (the default segmenter with "
        "part_moves=True) or a dotted path to a factory (n_clusters, random_state); several "
        "are compared side by side",
    )
    parser.add_argument("--json", metavar="FILE", help="write the rows and every scene's record")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")
    try:
        factories = {spec: estimator_factory(spec) for spec in args.estimator}
    except ValueError as exc:
        parser.error(str(exc))

    order = [name for name in FAMILIES if name in args.families]
    order.sort(key=lambda name: FAMILIES[name].held_out)  # the held-out family last
    print(
        f"seeds {args.first_seed}-{args.first_seed + args.seeds - 1}, noise as a fraction of the "
        f"image extent; estimators {', '.join(args.estimator)}"
    )
    print(HEADER, flush=True)
    rows, records, given_cache = [], [], {}
    start = time.perf_counter()
    for name in order:
        family = FAMILIES[name]
        reason = family.unavailable()
        if reason:
            print(f"{name:<20} skipped: {reason}", flush=True)
            continue
        seeds = range(args.first_seed, args.first_seed + args.seeds)
        if family.n_scenes:  # a real family's fixed scenes
            seeds = range(family.n_scenes)
        for setting in _settings(family, args.noise, args.missing, args.patterns):
            noise, fraction, pattern = setting
            kwargs = {
                "missing_fraction": fraction,
                "missing_pattern": "tracks" if pattern == "-" else pattern,
            }
            if noise is not None:
                kwargs["noise"] = noise
            scenes = []
            for seed in seeds:
                try:
                    scenes.append(family.scene(seed, **kwargs))
                except ValueError as exc:
                    print(f"  {name} seed {seed}: scene not drawn: {exc}", flush=True)
            for spec, factory in factories.items():
                found = [
                    evaluate(scene, factory, auto=args.auto, given=not args.no_given, given_cache=given_cache)
                    for scene in scenes
                ]
                row = summarize(found)
                print(_format_row(family, setting, spec, row), flush=True)
                rows.append(
                    {
                        "family": name,
                        "held_out": family.held_out,
                        "noise": noise,
                        "missing_fraction": fraction,
                        "missing_pattern": pattern,
                        "estimator": spec,
                        **row,
                    }
                )
                records.extend(
                    {
                        **r,
                        "estimator": spec,
                        "noise": noise,
                        "missing_fraction": fraction,
                        "missing_pattern": pattern,
                    }
                    for r in found
                )
    print(f"total {time.perf_counter() - start:.0f} s")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(
                {"argv": sys.argv[1:] if argv is None else list(argv), "rows": rows, "records": records},
                out,
                indent=1,
                default=str,
            )
        print(f"rows written to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
