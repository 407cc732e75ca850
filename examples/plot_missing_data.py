"""
Missing data: tracks lost and found
===================================

A tracker loses points and finds them again. Here the synthetic person
(10 parts x 20 tracks, 60 frames, 1 px of noise) loses 30% of its entries
in stretches of frames, as :func:`skchain.datasets.make_articulated`'s
``missing_pattern="tracks"`` draws them: no track is seen in every frame.
:class:`~skchain.KinematicChainEstimator` takes the ``NaN`` entries as they
are (see the :ref:`User Guide <missing-data>`).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error

scene = make_articulated("human", noise=1.0, missing_fraction=0.3, random_state=0)
print(f"{np.isnan(scene.X[:, ::2]).mean():.0%} of the entries missing; "
      f"{np.count_nonzero(scene.observed.all(axis=1))} of {len(scene.X)} tracks complete")

fig, ax = plt.subplots(figsize=(7, 3))
order = np.argsort(scene.labels, kind="stable")
ax.imshow(scene.observed[order], aspect="auto", cmap="gray", interpolation="nearest")
ax.set_xlabel("frame")
ax.set_ylabel("track (sorted by part)")
ax.set_title("observed entries (white)")
fig.tight_layout()

# %%
# The chain, from the gappy tracks
# --------------------------------
model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
scores = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)
print(f"misclassified: {segmentation_error(scene.labels, model.labels_):.1%}; "
      f"chain exact: {bool(scores['exact'])}")
print("observed share of each part's entries:", np.round(model.observed_shares_, 2))

# %%
# Every link is located in every frame, those where one of its parts was
# not seen included. Median distance of each recovered link position to the
# true one, against the same scene with complete tracks:


def link_errors(model):
    """Median image error of each link's position, in pixels."""
    part = {p: int(np.bincount(scene.labels[model.labels_ == p]).argmax())
            for p in model.segments_}
    return sorted(
        float(np.median(np.linalg.norm(position - scene.joints[tuple(sorted((part[a], part[b])))],
                                       axis=1)))
        for a, b, position in model.chains_[0].edges(data="position")
    )


complete = make_articulated("human", noise=1.0, random_state=0)
reference = KinematicChainEstimator(n_clusters=10, random_state=0).fit(complete.X)
print("30% lost :", np.round(link_errors(model), 1))
print("complete :", np.round(link_errors(reference), 1))
# The largest error is the same with complete tracks: it comes from that
# link (the point located on a hinge's axis need not be the generator's
# joint point), not from the gaps.

# %%
# How far it goes
# ---------------
# ``benchmarks/missing.py`` measures the patterns and fractions over many
# seeds; the user guide's table gives the figures. With 30% of the entries
# lost the chain is exact in 20 of 20 seeds at 1 px and 19 of 20 at 6.4 px
# (the paper's 1% of the image extent), as with complete tracks
# (``benchmarks/segmentation_bound.py``). With gaps the estimator fits once
# per first fill (``fill_neighbors``) and keeps the tightest tree, so such a
# fit costs three; ``model.fill_neighbors_`` tells which fill won.
