"""
The paper's synthetic person: Tables 1 and 2, Figure 2
======================================================

The synthetic human of Yan & Pollefeys has 10 rigid parts of 20 tracks:
joints at the neck, shoulders and hips, axes (hinges) at the elbows and
knees. :class:`skchain.KinematicChainEstimator` segments the trajectories,
rejects outliers, measures how close every pair of parts' motion subspaces
is, and links them by minimum spanning trees.
"""

# %%
# A scene with 1 pixel of noise over 60 frames.
import matplotlib.pyplot as plt
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, match_labels, segmentation_error
from skchain.plotting import plot_chain, plot_proximity, plot_trajectories

scene = make_articulated("human", noise=1.0, random_state=0)
model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
print(f"misclassified: {100 * segmentation_error(scene.labels, model.labels_):.1f}% of the tracks")
print(chain_scores(scene.chains, model.chains_, scene.labels, model.labels_))

# %%
# The segmentation, and the chain as a skeleton over frame 30: each part's
# centroid linked to its joints (circles) and axes (squares).
ax = plot_trajectories(scene.X, model=model, frame=29)
ax.figure.set_size_inches(5, 6)

# %%
# The paper's Table 1: the smallest principal angle between every pair of
# parts (in 1e-4 rad; the links of the recovered tree are framed). Linked
# parts share a direction, so their angle sits at the noise floor; the
# paper reports 221-397 for the links and 1454-8276 elsewhere at its noise.
names = {fitted: scene.part_names[true] for fitted, true in match_labels(scene.labels, model.labels_).items()}
ax = plot_proximity(model)
labels = [names[int(s)] for s in model.segments_]
ax.set_xticks(range(10), labels, rotation=90)
ax.set_yticks(range(10), labels)
ax.figure.set_size_inches(7, 6)

# %%
# The paper's Table 2: the second smallest angle is small only for an axis,
# which shares a second direction (the hinge). The paper reports 1102-1521
# for the elbows and knees against 4000-9700 elsewhere. Here the type is
# decided by the two parts' stacked trajectories instead (see the user
# guide): their 7th singular value over the noise's largest, about 1 or
# below for an axis (which spans one dimension fewer), since a thin limb
# makes the raw angle noisy.
ax = plot_proximity(model, second=True)
ax.set_xticks(range(10), labels, rotation=90)
ax.set_yticks(range(10), labels)
ax.figure.set_size_inches(7, 6)
for a, b, link in sorted(model.chains_[0].edges(data=True), key=lambda e: e[2]["angle"]):
    print(f"{names[a]:>6} - {names[b]:<6} {link['type']:5s} angle {1e4 * link['angle']:6.0f}  "
          f"second {1e4 * link['second_angle']:6.0f}  s7/noise {link['axis_statistic']:6.2f}")

# %%
# Every link is found and typed; the closest call is a hip, just above the
# cutoff of 1.05: a ball joint of a thin limb has an extra direction that
# only its thin side carries, which 1 pixel of noise nearly hides
# (``benchmarks/link_type_bound.py`` measures how much noise typing can
# survive at all).
#
# Figure 2: the recovered chain, and the true one beside it.
fig, (found, truth) = plt.subplots(1, 2, figsize=(10, 4))
plot_chain(model.chains_[0], names=names, ax=found)
found.set_title("recovered")
plot_chain(scene.chains[0], ax=truth)
truth.set_title("true")

# %%
# The joints' image trajectories come from intersecting the linked parts'
# affine hulls; their error against the truth, in pixels:
to_fitted = {true: fitted for fitted, true in match_labels(scene.labels, model.labels_).items()}
for (a, b), joint in scene.joints.items():
    edge = model.chains_[0].get_edge_data(to_fitted[a], to_fitted[b])
    if edge is not None and edge["type"] == "joint":
        error = np.linalg.norm(edge["position"] - joint, axis=1)
        print(f"{scene.part_names[a]:>6} - {scene.part_names[b]:<6} median {np.median(error):.2f} px")
plt.show()
