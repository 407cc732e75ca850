"""
Two people in one scene: the threshold (Figure 3, Table 3)
==========================================================

Several articulated objects in one scene make a forest: Algorithm 2 of the
paper grows a tree while the smallest link leaving it stays below a
threshold (0.1 rad in the paper, whose Table 3 shows the angles between
parts of different people all above about 0.16 rad). An angle threshold
needs a scale; under noise, unrelated parts' angles fall among the links'.
``threshold="auto"`` uses the gap between the parts' affine hulls in noise
units instead, which a shared joint closes.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores
from skchain.plotting import plot_chain, plot_trajectories
from skchain.utils._testing import GivenLabels

scene = make_articulated("human", n_objects=2, noise=1.0, random_state=0)
model = KinematicChainEstimator(n_clusters=20, random_state=0).fit(scene.X)
print(f"{len(model.chains_)} chains;", chain_scores(scene.chains, model.chains_, scene.labels, model.labels_))

# %%
# Figure 3: both people, their parts and skeletons.
ax = plot_trajectories(scene.X, model=model, frame=0)
ax.figure.set_size_inches(8, 5)

# %%
# Table 3: what separates the two people. For every pair of parts, the
# smallest angle and the hull gap, split into linked pairs, unlinked pairs
# of one person and pairs across people (with the true segmentation, so
# that every pair is known).
index = {int(s): k for k, s in enumerate(model.segments_)}
linked = {frozenset(e) for chain in scene.chains for e in chain.edges}
person = {p: k for k, chain in enumerate(scene.chains) for p in chain.nodes}


def pair_kinds(noise):
    seen = make_articulated("human", n_objects=2, noise=noise, random_state=0)
    fit = KinematicChainEstimator(segmenter=GivenLabels(seen.labels)).fit(seen.X)
    kinds = {"linked": [], "same person": [], "other person": []}
    for a, b, edge in fit.graph_.edges(data=True):
        kind = ("linked" if frozenset((a, b)) in linked
                else "same person" if person[a] == person[b] else "other person")
        kinds[kind].append((edge["angle"], edge["hull_gap"]))
    return fit, {k: np.array(v) for k, v in kinds.items()}


for noise in (1.0, 6.4):
    fit, kinds = pair_kinds(noise)
    print(f"noise {noise} px: {len(fit.chains_)} chains")
    for kind, values in kinds.items():
        print(f"  {kind:>12}: angle {values[:, 0].min():.3f}-{values[:, 0].max():.3f} rad, "
              f"hull gap {values[:, 1].min():8.1f}-{values[:, 1].max():10.1f}")

# %%
# At 6.4 px (1% of the image extent) the angles of linked pairs and of pairs
# across people overlap, so no angle threshold splits the scene; the hull
# gaps do not (links below 30, the automatic cut, other people far above).
fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
for ax, column, name in ((axes[0], 0, "smallest angle (rad)"), (axes[1], 1, "hull gap")):
    for kind, values in kinds.items():
        ax.hist(values[:, column], bins=np.geomspace(values[:, column].min(), values[:, column].max() + 1e-12, 20)
                if column else 20, alpha=0.6, label=kind)
    ax.set_xlabel(name)
axes[1].set_xscale("log")
axes[1].axvline(30, color="k", ls="--", label="auto cut (30)")
axes[0].axvline(0.1, color="k", ls="--", label="paper's 0.1 rad")
axes[0].legend(fontsize=8)
axes[1].legend(fontsize=8)
fig.suptitle("pairs of parts at 6.4 px of noise, true segmentation")
fig.tight_layout()

# %%
# The two recovered chains.
fig, axes = plt.subplots(1, len(model.chains_), figsize=(5 * len(model.chains_), 4), squeeze=False)
for ax, chain in zip(axes[0], model.chains_):
    plot_chain(chain, ax=ax)
plt.show()
