"""The whole-part search (``ArticulatedMotionClustering(part_moves=True)``) against the default.

Scenes of the kind the defaults were never tuned on, where an affine
4-dimensional model per part holds: ``make_articulated`` presets over 200
frames, 11-34 tracks a part, full motion amplitude, affine camera, noise
0.5% of the image extent. For each preset and each segmenter it prints
the misclassification of every seed, its mean, how many chains are
exact, the total residual against the true labelling's (negative: the
found labelling fits better than the truth) and the seconds a scene of
``KinematicChainEstimator(n_clusters=<true number>)``.

    python benchmarks/part_moves.py [--presets humanoid quadruped hand serial] [--seeds 3]

``benchmarks/families.py --estimator default part-moves`` compares the two
on the scene families, the real tracks and the held-out random trees.
"""

import argparse
import time
import warnings

import numpy as np

from skchain import KinematicChainEstimator
from skchain.cluster import ArticulatedMotionClustering
from skchain.cluster._articulated import total_residual
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error

FIRST_SEED = 100


def scene(preset, seed):
    return make_articulated(
        preset,
        n_frames=200,
        n_points=(11, 34),
        amplitude=1.0,
        noise=0.005,
        noise_units="extent",
        random_state=seed,
    )


def fit(scene, part_moves):
    k = int(scene.labels.max() + 1)
    segmenter = ArticulatedMotionClustering(k, part_moves=part_moves, random_state=0)
    start = time.perf_counter()
    model = KinematicChainEstimator(segmenter=segmenter, random_state=0).fit(scene.X)
    seconds = time.perf_counter() - start
    # The residual on the rows both labellings keep, against the truth's.
    kept = model.segmenter_.labels_ >= 0
    dim = segmenter.subspace_dim
    found = total_residual(scene.X[kept], model.segmenter_.labels_[kept], k, dim)
    truth = total_residual(scene.X[kept], scene.labels[kept], k, dim)
    exact = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"] == 1.0
    return segmentation_error(scene.labels, model.labels_), exact, found / truth - 1.0, seconds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--presets", nargs="+", default=["humanoid", "quadruped", "hand", "serial"])
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    seeds = range(FIRST_SEED, FIRST_SEED + args.seeds)
    print(
        f"seeds {seeds.start}-{seeds.stop - 1}; error per seed, mean, exact chains, "
        "residual vs truth, s/scene"
    )
    for preset in args.presets:
        scenes = [scene(preset, seed) for seed in seeds]
        for part_moves in (False, True):
            runs = [fit(s, part_moves) for s in scenes]
            errors, exact, residual, seconds = (np.array(column) for column in zip(*runs))
            print(
                f"{preset:10s} part_moves={part_moves!s:5s}  "
                + " ".join(f"{100 * e:5.1f}%" for e in errors)
                + f"  mean {100 * errors.mean():5.1f}%  exact {int(exact.sum())}/{len(runs)}"
                + f"  residual {100 * np.mean(residual):+.2f}%  {seconds.mean():.1f} s",
                flush=True,
            )


if __name__ == "__main__":
    main()
