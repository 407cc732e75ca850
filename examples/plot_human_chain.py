"""
The kinematic chain of a synthetic person
=========================================

The paper's synthetic human has 10 rigid parts: joints at the neck,
shoulders and hips, axes (hinges) at the elbows and knees.
:class:`skchain.KinematicChainEstimator` segments the trajectories, rejects
outliers, and links the parts by the angles between their motion subspaces.
"""

# %%
# A noise-free scene: 10 parts x 20 tracks, 60 frames.
import matplotlib.pyplot as plt
import networkx as nx
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated

scene = make_articulated("human", random_state=0)
model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
tree = model.chains_[0]
print(f"{len(model.chains_)} chain, {tree.number_of_edges()} links")

# %%
# Every link with its smallest and second angles and its type.
for a, b, link in sorted(tree.edges(data=True), key=lambda e: e[2]["angle"]):
    print(f"{a} - {b}: {link['type']:5s} angle {link['angle']:.2e} "
          f"second {link['second_angle']:.3f} statistic {link['axis_statistic']:.3g}")

# %%
# The proximity table (the paper's Table 1): near zero only for links.
print(np.round(model.proximity_, 3))

# %%
# The chain drawn at the mean image position of each part, and the
# recovered joint positions in the first frame.
tracks = scene.X.reshape(scene.X.shape[0], -1, 2)
where = {k: tracks[model.labels_ == k, 0].mean(axis=0) for k in tree.nodes}
fig, ax = plt.subplots(figsize=(4, 6))
ax.scatter(tracks[:, 0, 0], tracks[:, 0, 1], c=model.labels_, cmap="tab10", s=8)
styles = {"joint": "-", "axis": "--"}
nx.draw_networkx_edges(tree, where, ax=ax, style=[styles[t] for *_, t in tree.edges(data="type")])
for *_, link in tree.edges(data=True):
    ax.plot(*link["position"][0], "k+", ms=10)
ax.invert_yaxis()
ax.set_aspect("equal")
ax.set_title("Chain: solid = joint, dashed = axis")
plt.show()
