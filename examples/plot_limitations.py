"""
Limitations, measured: parts that barely move, noise, the camera
================================================================

Where the method stops working, each with a measured example:

- parts that barely move: their motion subspaces are mostly noise, so they
  cannot be told apart or linked (the estimator warns);
- link types under noise: a ball joint of a thin limb looks like a hinge
  once noise hides its thin side;
- the camera: the motion subspaces are 4-dimensional under an affine camera
  only; a mild perspective (the generator's camera at three object heights)
  costs little here, a strong one adds dimensions.
"""

# %%
import warnings

import matplotlib.pyplot as plt
import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error


def measure(seeds=range(3), **scene):
    """Mean misclassification, share of exact chains and of fits that warned."""
    rows = []
    for seed in seeds:
        data = make_articulated("human", random_state=seed, **scene)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            model = KinematicChainEstimator(10, random_state=0).fit(data.X)
        rows.append((
            segmentation_error(data.labels, model.labels_),
            chain_scores(data.chains, model.chains_, data.labels, model.labels_)["exact"],
            any(issubclass(w.category, UserWarning) for w in caught),
        ))
    return np.mean(rows, axis=0)


# %%
# Parts that barely move: the amplitude of every rotation scaled down (2.0
# is the generator's default), at 0.5 px of noise.
amplitudes = [0.1, 0.2, 0.3, 0.5, 1.0, 2.0]
results = np.array([measure(noise=0.5, motion=a) for a in amplitudes])
for a, (error, exact, warned) in zip(amplitudes, results):
    print(f"motion {a:3.1f}: misclassified {100 * error:5.1f}%, exact chains {exact:.2f}, warned {warned:.2f}")
fig, ax = plt.subplots(figsize=(5, 3))
ax.plot(amplitudes, results[:, 0], "s-", label="misclassification")
ax.plot(amplitudes, results[:, 1], "o-", label="exact chain (share of scenes)")
ax.set_xscale("log")
ax.set_xlabel("motion amplitude (rad)")
ax.legend()
fig.tight_layout()

# %%
# Link types under noise: every link is found up to several pixels of
# noise, but fewer scenes have every link typed right (see
# ``benchmarks/link_type_bound.py`` for why no method can do much better
# on these proportions).
for noise in (0.5, 2.0, 6.4):
    found, typed = [], []
    for seed in range(3):
        data = make_articulated("human", noise=noise, random_state=seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            model = KinematicChainEstimator(10, random_state=0).fit(data.X)
        scores = chain_scores(data.chains, model.chains_, data.labels, model.labels_)
        found.append(scores["exact"])
        typed.append(scores["link_type_accuracy"])
    print(f"noise {noise} px: exact chains {np.mean(found):.2f}, links typed right {np.mean(typed):.2f}")

# %%
# The camera: the generator's perspective camera (at three object heights)
# against the affine one, at 0.5 px.
for camera in ("affine", "perspective"):
    error, exact, _ = measure(noise=0.5, camera=camera)
    print(f"{camera:>11} camera: misclassified {100 * error:.2f}%, exact chains {exact:.2f}")
plt.show()
