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
misclassification on the neighbours' fill
(:func:`skchain.missing.read_gaps`) against the complete sequences.

    python benchmarks/missing.py --seeds 20 [--data ../shared/data/hopkins155]
"""

import argparse
import time
import warnings

import numpy as np

from skchain import KinematicChainEstimator, LocalSubspaceClustering
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error
from skchain.missing import read_gaps

PATTERNS = ("tracks", "occlusion", "random")
FRACTIONS = (0.0, 0.1, 0.3, 0.5)
NOISES = ((1.0, "1 px"), (6.4, "6.4 px (1% extent)"))


def synthetic(seeds):
    print(f"synthetic person, {len(seeds)} seeds: misclassification, exact chains, fit time")
    print(f"  {'noise':>18}  {'pattern':>9}  {'missing':>7}  {'error':>7}  {'exact':>6}  {'time':>6}")
    for noise, noise_name in NOISES:
        for pattern in PATTERNS:
            for fraction in FRACTIONS:
                if fraction == 0 and pattern != PATTERNS[0]:
                    continue  # one complete reference per noise level
                errors, exact, seconds = [], [], []
                for seed in seeds:
                    scene = make_articulated("human", noise=noise, missing_fraction=fraction,
                                             missing_pattern=pattern, random_state=seed)
                    start = time.perf_counter()
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", UserWarning)
                        try:
                            model = KinematicChainEstimator(10, random_state=0).fit(scene.X)
                        except ValueError:
                            errors.append(1.0)
                            exact.append(0.0)
                            continue
                    seconds.append(time.perf_counter() - start)
                    errors.append(segmentation_error(scene.labels, model.labels_))
                    exact.append(chain_scores(scene.chains, model.chains_, scene.labels,
                                              model.labels_)["exact"])
                shown = "complete" if fraction == 0 else pattern
                print(f"  {noise_name:>18}  {shown:>9}  {100 * fraction:6.0f}%  "
                      f"{100 * np.mean(errors):6.2f}%  {int(np.sum(exact)):>3}/{len(seeds):<2}  "
                      f"{np.mean(seconds):5.1f}s", flush=True)


def hopkins(path, fractions=(0.1, 0.3)):
    from skchain.datasets import load_hopkins155

    rng = np.random.default_rng(0)
    sequences = list(load_hopkins155(path))
    print(f"Hopkins 155 ({len(sequences)} sequences), entries removed at random: "
          f"LocalSubspaceClustering misclassification (mean / median)")
    for fraction in (0.0, *fractions):
        errors = []
        for seq in sequences:
            X = seq.X.copy()
            if fraction:
                frames = rng.uniform(size=(X.shape[0], X.shape[1] // 2)) < fraction
                X[np.repeat(frames, 2, axis=1)] = np.nan
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                gaps = read_gaps(X)
                labels = np.full(len(X), -1)
                labels[gaps.kept] = LocalSubspaceClustering(
                    seq.n_motions, random_state=0).fit(gaps.filled[gaps.kept]).labels_
            errors.append(segmentation_error(seq.labels, labels))
        print(f"  {100 * fraction:3.0f}% missing: {100 * np.mean(errors):5.2f}% / "
              f"{100 * np.median(errors):5.2f}%", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--data", help="Hopkins 155 directory (optional)")
    args = parser.parse_args()
    synthetic(range(args.seeds))
    if args.data:
        hopkins(args.data)


if __name__ == "__main__":
    main()
