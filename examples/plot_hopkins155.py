"""
Hopkins 155 against the published LSA figure
============================================

Motion segmentation on the Hopkins 155 benchmark (120 sequences of two
motions, 35 of three), one parameter set for all, the number of motions
given: :class:`skchain.LocalSubspaceClustering` with its defaults against the
published Local Subspace Affinity parameters (rank 4n, 6 neighbours,
``gamma=1``, dense affinity, no refinement), whose paper figure is 4.86%
mean misclassification. Reads the benchmark from ``SKCHAIN_HOPKINS155``.
"""

# %%
import os
import time

import matplotlib.pyplot as plt
import numpy as np

from skchain import LocalSubspaceClustering
from skchain.datasets import load_hopkins155
from skchain.metrics import segmentation_error

root = os.environ.get("SKCHAIN_HOPKINS155", os.path.join("..", "shared", "data", "hopkins155"))
PUBLISHED_LSA = dict(n_neighbors=6, gamma=1.0, affinity_neighbors=None, refine=None)

if not os.path.isdir(root):
    print(f"No Hopkins 155 copy at {root}: set SKCHAIN_HOPKINS155 to run this tutorial.")
else:
    sequences = load_hopkins155(root, coordinates="normalized")
    errors = {"defaults": [], "published LSA": []}
    start = time.perf_counter()
    for sequence in sequences:
        for name, params in (("defaults", {}), ("published LSA", PUBLISHED_LSA)):
            model = LocalSubspaceClustering(sequence.n_motions, random_state=0, **params)
            errors[name].append(100 * segmentation_error(sequence.labels, model.fit(sequence.X).labels_))
    motions = np.array([s.n_motions for s in sequences])
    print(f"{len(sequences)} sequences, both parameter sets, {time.perf_counter() - start:.1f} s")
    for name, values in errors.items():
        values = np.array(values)
        print(f"{name:>14}: mean {values.mean():.2f}%  median {np.median(values):.2f}%  "
              f"(2 motions {values[motions == 2].mean():.2f}%, 3 motions {values[motions == 3].mean():.2f}%)")

    # %%
    # Every sequence's error, sorted: most sequences are segmented
    # perfectly; a few degenerate or articulated ones carry the mean.
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name, values in errors.items():
        ax.plot(np.sort(values)[::-1], label=f"{name} (mean {np.mean(values):.2f}%)")
    ax.axhline(4.86, color="k", ls=":", label="published LSA, paper's mean 4.86%")
    ax.set_xlabel("sequences, worst first")
    ax.set_ylabel("misclassification (%)")
    ax.set_yscale("symlog", linthresh=1)
    ax.legend()
    fig.tight_layout()
    plt.show()
