"""How often ``n_clusters="auto"`` finds the true number of motions or parts.

Prints:

- Hopkins 155 (``--data``): sequences whose number of motions
  ``LocalSubspaceClustering(n_clusters="auto")`` gets right, for the 2- and
  3-motion sequences, the misclassification with the number chosen, and the
  wall time;
- synthetic independent rigid motions (2 to 12, ``--seeds`` scenes each, at
  0.5 and 2 pixels of noise): scenes with the right number;
- the synthetic arm (5 parts) and human (10 parts) with
  ``ArticulatedMotionClustering(n_clusters="auto")``: scenes with the right
  number, misclassification, and time against a fit given the number;
- with ``--grid-search FAMILY,...``: on scenes of those families
  (``benchmarks/_families.py``, seeds from ``--first-seed``),
  ``GridSearchCV(KinematicChainEstimator(random_state=0), {"n_clusters":
  [true - 2, ..., true + 2]}, cv=KFold(5, shuffle=True, random_state=0))``
  with the unlabeled ``score``: per family, the scenes where it picks the
  true number, those within one, and the choices (true number subtracted).
  The held-out family is run last.

    python benchmarks/n_clusters.py --data ../shared/data/hopkins155 --seeds 5
    python benchmarks/n_clusters.py --grid-search human,serial,random --seeds 4
"""

import argparse
import os
import time
import warnings

import numpy as np
from _families import FAMILIES, FIRST_SEED
from sklearn.model_selection import GridSearchCV, KFold

from skchain import KinematicChainEstimator, LocalSubspaceClustering
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import load_hopkins155, make_articulated, make_rigid_motions
from skchain.metrics import segmentation_error


def hopkins(path):
    start = time.perf_counter()
    found = {2: [], 3: []}
    for sequence in load_hopkins155(path, coordinates="normalized"):
        true_k = np.unique(sequence.labels).size
        model = LocalSubspaceClustering("auto", random_state=0).fit(sequence.X)
        found[true_k].append(
            (model.n_clusters_ == true_k, segmentation_error(sequence.labels, model.labels_))
        )
    for true_k, rows in found.items():
        rows = np.array(rows, dtype=float)
        print(
            f"Hopkins 155, {true_k} motions: right number in {int(rows[:, 0].sum())}/{len(rows)} "
            f"({100 * rows[:, 0].mean():.0f}%), misclassification {100 * rows[:, 1].mean():.2f}%"
        )
    print(f"  ({time.perf_counter() - start:.1f} s for all 155)")


def rigid(seeds):
    for noise in (0.5, 2.0):
        cells = []
        for n_motions in range(2, 13):
            right = sum(
                LocalSubspaceClustering("auto", max_clusters=15, random_state=0)
                .fit(make_rigid_motions(n_motions, noise=noise, random_state=seed)[0])
                .n_clusters_
                == n_motions
                for seed in seeds
            )
            cells.append(f"{n_motions}:{right}/{len(seeds)}")
        print(f"rigid motions, {noise} px (true number: scenes right)  " + "  ".join(cells))


def articulated(seeds):
    for preset, n_parts in (("arm", 5), ("human", 10)):
        for noise in (0.5, 2.0):
            right, errors, auto_time, fixed_time = 0, [], 0.0, 0.0
            for seed in seeds:
                scene = make_articulated(preset, noise=noise, random_state=seed)
                start = time.perf_counter()
                model = ArticulatedMotionClustering("auto", random_state=0).fit(scene.X)
                auto_time += time.perf_counter() - start
                start = time.perf_counter()
                ArticulatedMotionClustering(n_parts, random_state=0).fit(scene.X)
                fixed_time += time.perf_counter() - start
                right += model.n_clusters_ == n_parts
                errors.append(segmentation_error(scene.labels, model.labels_))
            print(
                f"{preset} ({n_parts} parts), {noise} px: right number {right}/{len(seeds)}, "
                f"misclassification {100 * np.mean(errors):.2f}%, "
                f"time {auto_time / fixed_time:.2f}x a fit given the number"
            )


def grid_search(families, seeds):
    """How often the unlabeled score's cross-validated grid search picks the true number of parts."""
    folds = KFold(5, shuffle=True, random_state=0)
    for name in sorted(families, key=lambda family: FAMILIES[family].held_out):
        family = FAMILIES[name]
        offsets, start = [], time.perf_counter()
        for seed in seeds:
            scene = family.scene(seed)
            true_k = int(np.unique(scene.labels[scene.labels >= 0]).size)
            grid = [k for k in range(true_k - 2, true_k + 3) if k >= 2]
            search = GridSearchCV(
                KinematicChainEstimator(random_state=0), {"n_clusters": grid}, cv=folds, error_score=np.nan
            ).fit(scene.X)
            offsets.append(search.best_params_["n_clusters"] - true_k)
        offsets = np.array(offsets)
        print(
            f"{name}{' (held out)' if family.held_out else ''}: true number in "
            f"{int(np.sum(offsets == 0))}/{len(offsets)}, within one in "
            f"{int(np.sum(np.abs(offsets) <= 1))}/{len(offsets)}; picked - true: "
            f"{offsets.tolist()} ({(time.perf_counter() - start) / len(offsets):.0f} s a scene)",
            flush=True,
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.environ.get("SKCHAIN_HOPKINS155"))
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--grid-search", help="comma-separated families of benchmarks/_families.py")
    parser.add_argument("--first-seed", type=int, default=FIRST_SEED)
    args = parser.parse_args()
    warnings.simplefilter("ignore", UserWarning)
    if args.grid_search:
        grid_search(args.grid_search.split(","), range(args.first_seed, args.first_seed + args.seeds))
        return
    seeds = range(args.seeds)
    if args.data and os.path.isdir(args.data):
        hopkins(args.data)
    else:
        print("Hopkins 155: no --data (or SKCHAIN_HOPKINS155) given, skipped")
    rigid(seeds)
    articulated(seeds)


if __name__ == "__main__":
    main()
