"""
A real person: the ``dancing`` sequence (Table 5, Figure 5)
===========================================================

The paper's real upper-body sequence ships with Hopkins 155 as ``dancing``:
268 KLT tracks over 40 frames, 5 groups (head and torso share one label;
the arms are upper and lower arm each). This tutorial reads it from the
folder named by the ``SKCHAIN_HOPKINS155`` environment variable (an
extracted Hopkins 155 copy) and says so when it is not there.
"""

# %%
import os

import matplotlib.pyplot as plt
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import load_hopkins_sequence
from skchain.metrics import match_labels, segmentation_error
from skchain.plotting import plot_chain, plot_proximity, plot_trajectories

root = os.environ.get("SKCHAIN_HOPKINS155", os.path.join("..", "shared", "data", "hopkins155"))
folder = os.path.join(root, "dancing")
if not os.path.isdir(folder):
    print(f"No dancing sequence at {folder}: set SKCHAIN_HOPKINS155 to an extracted "
          f"Hopkins 155 copy to run this tutorial.")
else:
    sequence = load_hopkins_sequence(folder)
    model = KinematicChainEstimator(n_clusters=sequence.n_motions, random_state=0).fit(sequence.X)
    kept = model.labels_ >= 0
    to_true = match_labels(sequence.labels[kept], model.labels_[kept])
    print(f"{sequence.X.shape[0]} tracks, {sequence.n_frames} frames; "
          f"{np.count_nonzero(~kept)} outliers; misclassified "
          f"{100 * segmentation_error(sequence.labels[kept], model.labels_[kept]):.1f}% of the rest")
    for chain in model.chains_:
        for a, b, link in sorted(chain.edges(data=True), key=lambda e: e[2]["angle"]):
            print(f"  true groups {to_true.get(a, a)} - {to_true.get(b, b)}: {link['type']}, "
                  f"angle {link['angle']:.4f} rad, hull gap {link['hull_gap']:.1f}")

    # %%
    # Figure 5: the groups and the recovered skeleton over the first frame.
    ax = plot_trajectories(sequence.X, model=model, frame=0)
    ax.figure.set_size_inches(6, 5)

    # %%
    # Table 5 of the paper (its own segmentation, head apart from the torso):
    # links at 0.0003-0.0011 rad, other pairs 0.0015-0.0145. The same order
    # of magnitude here (values in 1e-4 rad, links framed).
    plot_proximity(model)

    # %%
    # The tree.
    fig, ax = plt.subplots(figsize=(5, 4))
    plot_chain(model.chains_[0], names={s: f"group {to_true.get(s, s)}" for s in model.chains_[0]}, ax=ax)
    plt.show()
