"""How the whole chain estimator's cost grows with the number of trajectories.

Scenes from ``make_articulated`` (10 parts, 100 frames, 1 px of noise) with
P trajectories; for each P, prints the wall time of
``KinematicChainEstimator(10).fit`` and of its stages (segmentation, outlier
rejection, chain), the peak memory the fit added (tracemalloc), the
misclassification and whether the chain is exactly right.

    python benchmarks/scaling.py --sizes 1000 2000 4000
"""

import argparse
import time
import tracemalloc
import warnings

import numpy as np

from skchain import KinematicChainEstimator, SubspaceRANSAC
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error
from skchain.utils._testing import GivenLabels


def timed(function):
    start = time.perf_counter()
    result = function()
    return result, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000, 4000])
    args = parser.parse_args()
    warnings.simplefilter("ignore", UserWarning)
    print(f"{'P':>7} {'fit (s)':>8} {'segment':>8} {'reject':>7} {'chain':>6} {'peak MB':>8} {'error':>7} exact")
    rows = []
    for size in args.sizes:
        scene = make_articulated("human", n_points=size // 10, n_frames=100, noise=1.0, random_state=0)
        tracemalloc.start()
        model, total = timed(lambda: KinematicChainEstimator(10, random_state=0).fit(scene.X))
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        # The stages on their own, with the same inputs the fit gave them.
        segmenter, segment = timed(lambda: ArticulatedMotionClustering(10, random_state=0).fit(scene.X))
        rejector, reject = timed(lambda: SubspaceRANSAC(random_state=0).fit(scene.X, segmenter.labels_))
        _, chain = timed(lambda: KinematicChainEstimator(
            segmenter=GivenLabels(rejector.labels_), outlier_rejector="passthrough").fit(scene.X))
        error = segmentation_error(scene.labels, model.labels_)
        exact = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"]
        rows.append((size, total))
        print(f"{size:>7} {total:8.1f} {segment:8.1f} {reject:7.2f} {chain:6.2f} {peak:8.0f} "
              f"{100 * error:6.2f}% {bool(exact)}", flush=True)
    if len(rows) > 1:
        sizes, times = np.log(np.array(rows)).T
        slope = np.polyfit(sizes, times, 1)[0]
        print(f"time grows as P^{slope:.2f} over these sizes")


if __name__ == "__main__":
    main()
