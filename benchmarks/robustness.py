"""Robustness curves on the synthetic person: noise, outliers, missing data.

For every point of each sweep, over ``--seeds`` scenes (10 parts x 20
trajectories, 60 frames), prints the misclassification of the true inlier
tracks, the recall of the outliers (label -1) and the fraction of scenes
whose chain is exactly right (the edge set, after matching parts):

- noise from 0 to 2% of the image extent (12.8 px on 640 x 480);
- outlier trajectories (random walks) from 0 to 30% of the tracks, at 1 px;
- missing entries (tracks lost and found) from 0 to 50%, at 1 px.

With ``--plot FILE`` (matplotlib) it also draws the curves; ``--sweeps``
runs only some of them (without the plot).

    python benchmarks/robustness.py --seeds 10 --plot robustness.png
    python benchmarks/robustness.py --seeds 20 --sweeps missing
"""

import argparse
import time
import warnings

import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, outlier_recall, segmentation_error

NOISE_FRACTIONS = (0.0, 0.0025, 0.005, 0.01, 0.015, 0.02)
OUTLIER_FRACTIONS = (0.0, 0.05, 0.1, 0.2, 0.3)
MISSING_FRACTIONS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
SWEEPS = ("noise", "outliers", "missing")


def point(seeds, **scene_params):
    """(misclassification, outlier recall or NaN, fraction of exact chains)."""
    errors, recalls, exact = [], [], []
    for seed in seeds:
        scene = make_articulated("human", random_state=seed, **scene_params)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            try:
                model = KinematicChainEstimator(10, random_state=0).fit(scene.X)
            except ValueError:  # counted as a failure of every score
                errors.append(1.0)
                recalls.append(0.0)
                exact.append(0.0)
                continue
        inliers = scene.labels >= 0
        errors.append(segmentation_error(scene.labels[inliers], model.labels_[inliers]))
        if not inliers.all():
            recalls.append(outlier_recall(scene.labels, model.labels_))
        exact.append(chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"])
    recall = np.mean(recalls) if recalls else np.nan
    return np.mean(errors), recall, np.mean(exact)


def sweep(title, values, label, seeds, make_params):
    print(title)
    print(f"  {label:>14}  {'error':>7}  {'outlier recall':>14}  {'exact chains':>12}")
    rows = []
    for value in values:
        start = time.perf_counter()
        error, recall, exact = point(seeds, **make_params(value))
        rows.append((value, error, recall, exact))
        recall_text = "—" if np.isnan(recall) else f"{100 * recall:.1f}%"
        print(f"  {value:>14g}  {100 * error:6.2f}%  {recall_text:>14}  {exact:>12.2f}"
              f"  ({time.perf_counter() - start:.0f} s)", flush=True)
    return np.array(rows, dtype=float)


def plot(noise, outliers, missing, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    for ax, rows, xlabel, scale in (
        (axes[0], noise, "noise (% of the image extent)", 100),
        (axes[1], outliers, "outlier trajectories (%)", 100),
        (axes[2], missing, "missing entries, tracks lost (%)", 100),
    ):
        ax.plot(scale * rows[:, 0], rows[:, 3], "o-", label="exact chain (fraction of scenes)")
        ax.plot(scale * rows[:, 0], rows[:, 1], "s-", label="misclassification")
        if not np.all(np.isnan(rows[:, 2])):
            ax.plot(scale * rows[:, 0], rows[:, 2], "^-", label="outlier recall")
        ax.set_xlabel(xlabel)
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="center left")
    axes[1].legend(fontsize=8, loc="center left")
    axes[2].legend(fontsize=8, loc="center left")
    fig.suptitle("synthetic person, KinematicChainEstimator(10)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"plot written to {path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--plot", help="write the curves to this PNG (needs matplotlib)")
    parser.add_argument("--sweeps", nargs="+", choices=SWEEPS, default=list(SWEEPS),
                        help="run only these sweeps (--plot needs all three)")
    args = parser.parse_args()
    if args.plot and set(args.sweeps) != set(SWEEPS):
        parser.error("--plot draws all three sweeps; drop --sweeps or --plot")
    seeds = range(args.seeds)
    noise = outliers = missing = None
    if "noise" in args.sweeps:
        noise = sweep(
        f"noise ({args.seeds} seeds)", NOISE_FRACTIONS, "extent fraction", seeds,
            lambda value: {"noise": value, "noise_units": "extent"},
        )
    if "outliers" in args.sweeps:
        outliers = sweep(
            f"outlier trajectories at 1 px ({args.seeds} seeds)", OUTLIER_FRACTIONS, "outlier fraction",
            seeds, lambda value: {"noise": 1.0, "outlier_fraction": value},
        )
    if "missing" in args.sweeps:
        missing = sweep(
            f"missing entries (tracks lost and found) at 1 px ({args.seeds} seeds)", MISSING_FRACTIONS,
            "missing fraction", seeds, lambda value: {"noise": 1.0, "missing_fraction": value},
        )
    if args.plot:
        plot(noise, outliers, missing, args.plot)


if __name__ == "__main__":
    main()
