"""Missing data: segmentation and chains when tracks are lost, against complete data.

On the synthetic person (10 parts x 20 trajectories, 60 frames), over
``--seeds`` scenes, for each pattern of missing entries of
:func:`skchain.datasets.make_articulated` (``tracks`` lost and found,
``occlusion`` by a sweeping band, ``random`` entries) and each fraction, at
1 px and at 1% of the image extent (6.4 px, the paper's level): the
misclassification of the true parts, the fraction of scenes whose chain is
exactly right, and the fit time; the complete scenes (fraction 0) are the
reference.

With ``--data DIR`` (Hopkins 155), it also removes entries at random from
every sequence and reports :class:`~skchain.LocalSubspaceClustering`'s
misclassification with those gaps against the complete sequences.

With ``--kt3dmoseg DIR`` (the 22 KITTI clips of KT3DMoSeg, real tracks
born and lost at any frame), a per-clip table of
:class:`~skchain.LocalSubspaceClustering` with the number of motions given:
misclassification over all labelled tracks (-1 counts as wrong), the share
left -1 and the fit time, over the whole clip and summed over sliding windows
of ``--windows`` frames and longer (``LocalSubspaceClustering(window=)``),
with the mean and median of the tuning half, of the held-out half
(``HELD_OUT``, fixed by name before any result was seen) and of all 22.

``--patterns`` names the loss patterns of the synthetic section (those
:func:`~skchain.datasets.make_articulated` does not know are skipped with a
note), ``--fill-neighbors 16 12 24`` gives the chain several first fills there
(one fit per fill), ``--skip-synthetic`` leaves that section out, and ``--cost`` times
:class:`~skchain.LocalSubspaceClustering` with 30% of the entries lost
against the complete scene, on 1,000 and on 10,000 tracks (over the whole
clip and with ``window=8``), with the peak memory that Python allocated
(``tracemalloc``, in a second, untimed fit), then
:class:`~skchain.KinematicChainEstimator` on the person the same way (tracks
lost and found, and KLT-like losses; with three first fills on 1,000).

    python benchmarks/missing.py --seeds 20 [--data ../shared/data/hopkins155]
    python benchmarks/missing.py --skip-synthetic --kt3dmoseg ../shared/data/kt3dmoseg --cost
"""

import argparse
import time
import tracemalloc
import warnings

import numpy as np

from skchain import KinematicChainEstimator, LocalSubspaceClustering
from skchain.datasets import make_articulated, make_rigid_motions
from skchain.metrics import chain_scores, segmentation_error

PATTERNS = ("tracks", "occlusion", "random")
try:  # the generator's full list, where it has more patterns
    from skchain.datasets._loss_patterns import MISSING_PATTERNS as KNOWN_PATTERNS
except ImportError:
    KNOWN_PATTERNS = PATTERNS

# KT3DMoSeg clips kept out of all tuning, chosen by name (whole KITTI
# sequences, 11 of the 22 clips) before any result was measured.
HELD_OUT = (
    "Seq011_Clip01",
    "Seq013_Clip01",
    "Seq013_Clip02",
    "Seq028_Clip01",
    "Seq028_Clip02",
    "Seq028_clip03",
    "Seq038_Clip01",
    "Seq038_Clip02",
    "Seq059_Clip01",
    "Seq071_Clip01",
    "Seq095_Clip01",
)
FRACTIONS = (0.0, 0.1, 0.3, 0.5)
NOISES = ((1.0, "1 px"), (6.4, "6.4 px (1% extent)"))


def synthetic(seeds, patterns=PATTERNS, fill_neighbors=16):
    unknown = [p for p in patterns if p not in KNOWN_PATTERNS]
    if unknown:
        print(f"  (skipped: make_articulated has no loss pattern {', '.join(unknown)} here)")
    patterns = [p for p in patterns if p in KNOWN_PATTERNS]
    print(f"synthetic person, {len(seeds)} seeds: misclassification, exact chains, fit time")
    print(f"  {'noise':>18}  {'pattern':>9}  {'missing':>7}  {'error':>7}  {'exact':>6}  {'time':>6}")
    for noise, noise_name in NOISES:
        for pattern in patterns:
            for fraction in FRACTIONS:
                if fraction == 0 and pattern != patterns[0]:
                    continue  # one complete reference per noise level
                errors, exact, seconds = [], [], []
                for seed in seeds:
                    scene = make_articulated(
                        "human",
                        noise=noise,
                        missing_fraction=fraction,
                        missing_pattern=pattern,
                        random_state=seed,
                    )
                    start = time.perf_counter()
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", UserWarning)
                        try:
                            model = KinematicChainEstimator(
                                10, fill_neighbors=fill_neighbors, random_state=0
                            ).fit(scene.X)
                        except ValueError:
                            errors.append(1.0)
                            exact.append(0.0)
                            continue
                    seconds.append(time.perf_counter() - start)
                    errors.append(segmentation_error(scene.labels, model.labels_))
                    exact.append(
                        chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"]
                    )
                shown = "complete" if fraction == 0 else pattern
                print(
                    f"  {noise_name:>18}  {shown:>9}  {100 * fraction:6.0f}%  "
                    f"{100 * np.mean(errors):6.2f}%  {int(np.sum(exact)):>3}/{len(seeds):<2}  "
                    f"{np.mean(seconds):5.1f}s",
                    flush=True,
                )


def hopkins(path, fractions=(0.1, 0.3)):
    from skchain.cluster._windows import auto_window
    from skchain.datasets import load_hopkins155

    rng = np.random.default_rng(0)
    sequences = list(load_hopkins155(path))
    print(
        f"Hopkins 155 ({len(sequences)} sequences), entries removed at random: "
        f"LocalSubspaceClustering misclassification (mean / median), and the sequences "
        f"where window='auto' would slide windows"
    )
    affine, affine_5 = [], []
    for fraction in (0.0, *fractions):
        errors, windowed = [], 0
        for seq in sequences:
            X = seq.X.copy()
            if fraction:
                frames = rng.uniform(size=(X.shape[0], X.shape[1] // 2)) < fraction
                X[np.repeat(frames, 2, axis=1)] = np.nan
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                labels = LocalSubspaceClustering(seq.n_motions, random_state=0).fit(X).labels_
            errors.append(segmentation_error(seq.labels, labels))
            windowed += auto_window(X) is not None
            if fraction == 0:
                affine.append(max(affine_fit_rms(seq.X, seq.labels), default=np.nan))
                affine_5.append(max(affine_fit_rms(seq.X, seq.labels, n_frames=5), default=np.nan))
        print(
            f"  {100 * fraction:3.0f}% missing: {100 * np.mean(errors):5.2f}% / "
            f"{100 * np.median(errors):5.2f}%; window='auto' windows {windowed} of {len(sequences)}",
            flush=True,
        )
    print(
        f"  the true motions' affine-camera fit (worst motion's RMS residual), median over the "
        f"sequences: {np.nanmedian(affine):.2f} px over all frames, "
        f"{np.nanmedian(affine_5):.2f} px over the first 5"
    )


def affine_fit_rms(X, labels, n_frames=None):
    """RMS residual (pixels) of each true motion's observed entries to its own rank-4 subspace.

    The fit an affine camera allows a rigid motion: a 4-dimensional linear
    subspace (three for the shape, one for the translation), fitted to the
    observed entries only (:func:`skchain.missing.fit_observed_subspace`)
    over the first ``n_frames`` frames (all by default). Motions with fewer
    than 10 tracks seen in more than 4 frames are left out.
    """
    from skchain.missing import ARTICULATED_SHARE, fit_observed_subspace, read_gaps

    X = X if n_frames is None else X[:, : 2 * n_frames]
    gaps = read_gaps(X, share=ARTICULATED_SHARE)  # every track seen in 3 frames or more
    rms = []
    for motion in np.unique(labels[labels >= 0]):
        members = (labels == motion) & gaps.kept & (gaps.observed.sum(axis=1) > 4)
        if members.sum() < 10:
            continue
        weights = gaps.weights[members]
        basis, completed = fit_observed_subspace(X[members], weights, gaps.filled[members], 4)
        residual = (completed - (completed @ basis) @ basis.T)[weights > 0]
        dof = max(int((weights > 0).sum()) - 4 * (int(members.sum()) + X.shape[1]), 1)
        rms.append(float(np.sqrt(np.sum(residual**2) / dof)))
    return rms


def kt3dmoseg(path, out=None, windows=(8,)):
    from skchain.cluster import ArticulatedMotionClustering
    from skchain.cluster._windows import auto_window
    from skchain.datasets import load_kt3dmoseg

    clips = load_kt3dmoseg(path)
    print(
        f"KT3DMoSeg ({len(clips)} clips), k given: misclassification over all labelled tracks "
        f"(-1 counts as wrong) of LocalSubspaceClustering (LSA) over the whole clip and over "
        f"windows of {windows[0]} frames and longer (LSA-w; auto: the window that "
        f"window='auto' takes), and of ArticulatedMotionClustering "
        f"(AMC); the true motions' affine-camera fit (worst motion's RMS residual, px) over all "
        f"frames and over the first 5"
    )
    header = (
        f"  {'clip':<14} {'half':>8} {'frames':>6} {'tracks':>6} {'missing':>7} {'k':>2} "
        f"{'LSA':>7} {'-1':>6} {'LSA-w':>7} {'-1':>6} {'auto':>4} {'AMC':>7} {'affine':>7} {'5 fr.':>6}"
    )
    print(header)
    results = []
    for clip in clips:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            lsa = LocalSubspaceClustering(clip.n_motions, window=None, random_state=0).fit(clip.X).labels_
            by_window = {
                window: LocalSubspaceClustering(clip.n_motions, window=window, random_state=0)
                .fit(clip.X)
                .labels_
                for window in windows
            }
            lsa_window = by_window[windows[0]]
            amc = ArticulatedMotionClustering(clip.n_motions, random_state=0).fit(clip.X).labels_
        row = {
            "clip": clip.name,
            "half": "held-out" if clip.name in HELD_OUT else "tuning",
            "frames": clip.n_frames,
            "tracks": len(clip.X),
            "missing": 1 - clip.observed.mean(),
            "k": clip.n_motions,
            "lsa": segmentation_error(clip.labels, lsa),
            "unlabeled": np.mean(lsa < 0),
            "lsa_window": segmentation_error(clip.labels, lsa_window),
            # The window that window="auto" would take on this clip.
            "auto": auto_window(clip.X),
            "unlabeled_window": np.mean(lsa_window < 0),
            "by_window": {w: segmentation_error(clip.labels, labels) for w, labels in by_window.items()},
            "amc": segmentation_error(clip.labels, amc),
            "affine": max(affine_fit_rms(clip.X, clip.labels), default=np.nan),
            "affine_5": max(affine_fit_rms(clip.X, clip.labels, n_frames=5), default=np.nan),
        }
        results.append(row)
        print(
            f"  {row['clip']:<14} {row['half']:>8} {row['frames']:>6} {row['tracks']:>6} "
            f"{100 * row['missing']:6.1f}% {row['k']:>2} {100 * row['lsa']:6.2f}% "
            f"{100 * row['unlabeled']:5.1f}% {100 * row['lsa_window']:6.2f}% "
            f"{100 * row['unlabeled_window']:5.1f}% {'-' if row['auto'] is None else row['auto']:>4} "
            f"{100 * row['amc']:6.2f}% {row['affine']:6.2f} "
            f"{row['affine_5']:6.2f}",
            flush=True,
        )
    summary = []
    for name in ("tuning", "held-out", "all"):
        rows = [r for r in results if name in ("all", r["half"])]
        summary.append((name, rows))
        print(
            f"  {name:>8} ({len(rows)} clips): LSA mean {100 * np.mean([r['lsa'] for r in rows]):5.2f}%, "
            f"median {100 * np.median([r['lsa'] for r in rows]):5.2f}%; LSA-w mean "
            f"{100 * np.mean([r['lsa_window'] for r in rows]):5.2f}%, median "
            f"{100 * np.median([r['lsa_window'] for r in rows]):5.2f}%; AMC mean "
            f"{100 * np.mean([r['amc'] for r in rows]):5.2f}%; affine fit median "
            f"{np.nanmedian([r['affine'] for r in rows]):.2f} px (5 frames: "
            f"{np.nanmedian([r['affine_5'] for r in rows]):.2f} px)"
        )
    if len(windows) > 1:
        print("  LSA over windows of each shortest length: mean misclassification")
        for window in windows:
            means = [
                100 * np.mean([r["by_window"][window] for r in results if name in ("all", r["half"])])
                for name in ("tuning", "held-out", "all")
            ]
            print(
                f"    {window:>3} frames: tuning {means[0]:5.2f}%, held-out {means[1]:5.2f}%, "
                f"all {means[2]:5.2f}%"
            )
    if out:
        _write_kt3dmoseg_table(out, results, summary)


def _write_kt3dmoseg_table(out, results, summary):
    """The per-clip table as reStructuredText, for docs/benchmarks.rst to include."""
    columns = ("clip", "half", "frames", "tracks", "missing", "k", "LSA", "-1", "LSA-w", "-1", "auto", "AMC")
    columns += ("affine px", "5 frames")
    cells = [
        (
            r["clip"],
            r["half"],
            str(r["frames"]),
            str(r["tracks"]),
            f"{100 * r['missing']:.0f}%",
            str(r["k"]),
            f"{100 * r['lsa']:.1f}%",
            f"{100 * r['unlabeled']:.1f}%",
            f"{100 * r['lsa_window']:.1f}%",
            f"{100 * r['unlabeled_window']:.1f}%",
            "-" if r["auto"] is None else str(r["auto"]),
            f"{100 * r['amc']:.1f}%",
            f"{r['affine']:.2f}",
            f"{r['affine_5']:.2f}",
        )
        for r in results
    ]
    for name, rows in summary:
        cells.append(
            (
                f"mean, {name}",
                "",
                "",
                "",
                "",
                "",
                f"{100 * np.mean([r['lsa'] for r in rows]):.1f}%",
                f"{100 * np.mean([r['unlabeled'] for r in rows]):.1f}%",
                f"{100 * np.mean([r['lsa_window'] for r in rows]):.1f}%",
                f"{100 * np.mean([r['unlabeled_window'] for r in rows]):.1f}%",
                f"{sum(r['auto'] is not None for r in rows)} of {len(rows)}",
                f"{100 * np.mean([r['amc'] for r in rows]):.1f}%",
                f"{np.nanmedian([r['affine'] for r in rows]):.2f}",
                f"{np.nanmedian([r['affine_5'] for r in rows]):.2f}",
            )
        )
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(columns)]
    rule = "  ".join("=" * w for w in widths)
    lines = [
        ".. Written by benchmarks/missing.py --skip-synthetic --kt3dmoseg DIR --out DIR; do not edit.",
        "",
        rule,
        "  ".join(c.ljust(w) for c, w in zip(columns, widths)),
        rule,
        *("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in cells),
        rule,
        "",
    ]
    path = f"{out}/kt3dmoseg.rst"
    with open(path, "w") as file:
        file.write("\n".join(lines))
    print(f"  table written to {path}")


def _lose_entries(X, fraction, rng):
    """``X`` with ``fraction`` of its frames unobserved, each track over one stretch."""
    n_frames = X.shape[1] // 2
    length = int(round(fraction * n_frames))
    start = rng.integers(0, n_frames - length + 1, size=len(X))
    frames = np.arange(n_frames)
    lost = (frames >= start[:, None]) & (frames < (start + length)[:, None])
    X = X.copy()
    X[np.repeat(lost, 2, axis=1)] = np.nan
    return X


def _fit_seconds(model, X):
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model.fit(X)
    return time.perf_counter() - start


def _timed_fit(model, X, *, memory=True):
    """Seconds of one fit and, with ``memory``, the peak Python allocated in a second one.

    ``tracemalloc`` slows every allocation, the gappy fits' many small ones
    the most (on 1,000 tracks it doubles their time), so the time is taken
    without it and the peak in a fit of its own.
    """
    seconds = _fit_seconds(model, X)
    if not memory:
        return seconds, None
    tracemalloc.start()
    _fit_seconds(model, X)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return seconds, peak


def cost(sizes=(1_000, 10_000), fraction=0.3):
    print(
        f"Cost of gaps: LocalSubspaceClustering on 10 rigid motions over 30 frames, "
        f"{100 * fraction:.0f}% of the entries lost (one stretch per track), against complete"
    )
    print(
        f"  {'tracks':>7}  {'complete':>9}  {'gappy':>9}  {'ratio':>6}  {'peak memory':>12}  {'error':>6}"
        f"  {'window=8':>9}  {'ratio':>6}  {'peak memory':>12}  {'error':>6}"
    )
    for n_tracks in sizes:
        X, labels = make_rigid_motions(10, n_points=n_tracks // 10, n_frames=30, noise=1.0, random_state=0)
        gappy = _lose_entries(X, fraction, np.random.default_rng(0))
        complete_seconds, _ = _timed_fit(LocalSubspaceClustering(10, random_state=0), X, memory=False)
        cells = []
        for window in (None, 8):
            model = LocalSubspaceClustering(10, window=window, random_state=0)
            seconds, peak = _timed_fit(model, gappy)
            error = segmentation_error(labels, model.labels_)
            cells.append(
                f"  {seconds:8.2f}s  {seconds / complete_seconds:5.2f}x  {peak / 2**30:9.2f} GB"
                f"  {100 * error:5.2f}%"
            )
        print(f"  {n_tracks:>7}  {complete_seconds:8.2f}s" + "".join(cells), flush=True)


def chain_cost(sizes=(1_000, 10_000), fraction=0.3, patterns=("tracks", "klt")):
    """The chain estimator on the person with ``fraction`` lost, against the complete person."""
    print(
        f"Cost of gaps: KinematicChainEstimator(10) on the person (100 frames, 1 px), "
        f"{100 * fraction:.0f}% of the entries lost, against complete; three fills on 1,000 tracks only"
    )
    print(
        f"  {'tracks':>7}  {'pattern':>7}  {'complete':>9}  {'one fill':>16}  {'peak memory':>11}"
        f"  {'three fills':>16}"
    )
    for n_tracks in sizes:
        for pattern in patterns:
            scene = {"n_points": n_tracks // 10, "n_frames": 100, "noise": 1.0, "random_state": 0}
            complete = make_articulated("human", **scene).X
            gappy = make_articulated("human", missing_fraction=fraction, missing_pattern=pattern, **scene).X
            reference = KinematicChainEstimator(10, random_state=0)
            complete_seconds, _ = _timed_fit(reference, complete, memory=False)
            cells, peaks = [], []
            for fills in (16, (16, 12, 24)) if n_tracks <= 1_000 else (16,):
                model = KinematicChainEstimator(10, fill_neighbors=fills, random_state=0)
                seconds, peak = _timed_fit(model, gappy)
                cells.append(f"{seconds:6.1f}s {seconds / complete_seconds:5.2f}x")
                peaks.append(peak)
            cells += ["-"] * (2 - len(cells))
            print(
                f"  {n_tracks:>7}  {pattern:>7}  {complete_seconds:8.2f}s  {cells[0]:>16}"
                f"  {peaks[0] / 2**30:8.2f} GB  {cells[1]:>16}",
                flush=True,
            )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--patterns",
        default=",".join(PATTERNS),
        help=f"comma-separated loss patterns (known here: {', '.join(KNOWN_PATTERNS)})",
    )
    parser.add_argument(
        "--fill-neighbors",
        type=int,
        nargs="+",
        default=[16],
        help="the chain's fill_neighbors on the synthetic person (several: one fit per fill)",
    )
    parser.add_argument("--skip-synthetic", action="store_true")
    parser.add_argument("--data", help="Hopkins 155 directory (optional)")
    parser.add_argument("--kt3dmoseg", help="KT3DMoSeg directory (optional)")
    parser.add_argument(
        "--windows",
        type=int,
        nargs="+",
        default=[8],
        help="shortest windows of the windowed LSA on KT3DMoSeg, frames (the table has the first)",
    )
    parser.add_argument("--cost", action="store_true", help="time gappy against complete fits")
    parser.add_argument("--out", help="write the KT3DMoSeg table here (docs/benchmarks/generated)")
    args = parser.parse_args()
    if not args.skip_synthetic:
        fills = args.fill_neighbors[0] if len(args.fill_neighbors) == 1 else tuple(args.fill_neighbors)
        synthetic(range(args.seeds), [p.strip() for p in args.patterns.split(",") if p.strip()], fills)
    if args.data:
        hopkins(args.data)
    if args.kt3dmoseg:
        kt3dmoseg(args.kt3dmoseg, out=args.out, windows=args.windows)
    if args.cost:
        cost()
        chain_cost()


if __name__ == "__main__":
    main()
