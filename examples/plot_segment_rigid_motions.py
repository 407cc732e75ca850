"""
Segmenting independently moving objects
=======================================

Three rigid bodies move independently before an affine camera. Their
trajectories lie on three 4-dimensional subspaces, and
:class:`skchain.LocalSubspaceClustering` recovers which track belongs to
which body.
"""

# %%
# A synthetic scene: 3 bodies x 50 tracks over 30 frames, 0.5 px of noise.
# ``X`` has one trajectory per row, columns ``x_1, y_1, x_2, y_2, ...``.
import matplotlib.pyplot as plt
import numpy as np

from skchain import LocalSubspaceClustering
from skchain.datasets import make_rigid_motions
from skchain.metrics import segmentation_error

X, truth = make_rigid_motions(n_motions=3, random_state=0)
print(X.shape)

# %%
# Segment, and score against the truth under the best matching of labels.
model = LocalSubspaceClustering(n_clusters=3, random_state=0).fit(X)
print(f"misclassification: {100 * segmentation_error(truth, model.labels_):.2f} %")
print(f"rank of the projection: {model.rank_}")

# %%
# The tracks in the image, coloured by segment.
tracks = X.reshape(X.shape[0], -1, 2)
fig, ax = plt.subplots(figsize=(6, 4.5))
for k in range(3):
    for track in tracks[model.labels_ == k]:
        ax.plot(track[:, 0], track[:, 1], color=f"C{k}", lw=0.6)
ax.set_title("Trajectories coloured by segment")
ax.invert_yaxis()
ax.set_aspect("equal")

# %%
# The affinity matrix, rows sorted by segment: three bright blocks.
order = np.argsort(model.labels_, kind="stable")
fig, ax = plt.subplots(figsize=(4.5, 4.5))
ax.imshow(model.affinity_matrix_[np.ix_(order, order)], cmap="magma")
ax.set_title("Local Subspace Affinity")
plt.show()
