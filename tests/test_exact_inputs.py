"""Exact data never breaks a fit: noise-free, integer-rounded and duplicated tracks, with gaps or without.

Noise-free tracks are the limit every solve must reach, not a singular case;
rounding to whole pixels and duplicated tracks (a tracker that reports a
point twice) are legal input too. Every public estimator, and its predict,
transform and score, may refuse such input only with a ValueError; and less
noise must never cost accuracy (the tests at the end).
"""

import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from skchain import KinematicChainEstimator, LocalSubspaceClustering, SubspaceRANSAC
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated, make_rigid_motions
from skchain.metrics import chain_scores, segmentation_error
from skchain.missing import observed_dimension, read_gaps
from skchain.subspace import motion_dimension

try:  # the generator's own loss patterns beyond the three drawn here, where it has them
    from skchain.datasets._loss_patterns import MISSING_PATTERNS

    GENERATOR_PATTERNS = tuple(p for p in MISSING_PATTERNS if p in ("klt", "events", "mix"))
except ImportError:
    GENERATOR_PATTERNS = ()

EXAMPLES = settings(
    max_examples=int(os.environ.get("SKCHAIN_EXACT_EXAMPLES", 12)),
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)

ROUNDINGS = (0.0, 1.0, 20.0)  # none, whole pixels, a 20-pixel grid
DUPLICATES = ("none", "some", "all")
GAPS = ("none", "random", "births and deaths", "occluded stretch", *GENERATOR_PATTERNS)


def _scene(kind, seed, pattern=None, fraction=0.0):
    """A small noise-free scene: (X, labels, n_parts)."""
    if kind == "arm":
        lost = {} if pattern is None else dict(missing_fraction=fraction, missing_pattern=pattern)
        scene = make_articulated("arm", n_points=10, n_frames=16, noise=0.0, random_state=seed, **lost)
        return scene.X, scene.labels, 5
    X, labels = make_rigid_motions(2, n_points=12, n_frames=12, noise=0.0, random_state=seed)
    return X, labels, 2


def _edit(X, labels, rounding, duplicates, still, rng):
    """Rounded to a grid, tracks repeated, or every track the same point."""
    if still:
        X = np.tile(X[:1], (len(X), 1))
    if rounding:
        X = np.round(X / rounding) * rounding
    if duplicates != "none":
        copies = (
            np.arange(len(X))
            if duplicates == "all"
            else rng.choice(len(X), size=max(2, len(X) // 10), replace=False)
        )
        X, labels = np.vstack([X, X[copies]]), np.concatenate([labels, labels[copies]])
    return X, labels


def _lose(X, gaps, fraction, rng):
    """``X`` with frames unobserved (x and y together) in one of the patterns."""
    n_tracks, n_frames = X.shape[0], X.shape[1] // 2
    lost = np.zeros((n_tracks, n_frames), dtype=bool)
    if gaps == "random":
        lost = rng.uniform(size=lost.shape) < fraction
    elif gaps == "births and deaths":
        # Each track lives over one window of the clip, as a tracker's do.
        length = rng.integers(max(1, int((1 - 2 * fraction) * n_frames)), n_frames + 1, n_tracks)
        start = rng.integers(0, n_frames - length + 1)
        frames = np.arange(n_frames)
        lost = (frames < start[:, None]) | (frames >= (start + length)[:, None])
    elif gaps == "occluded stretch":
        hidden = rng.uniform(size=n_tracks) < 2 * fraction
        first = rng.integers(0, n_frames // 2)
        lost[hidden, first : first + n_frames // 2] = True
    X = X.copy()
    X[np.repeat(lost, 2, axis=1)] = np.nan
    return X


@st.composite
def exact_inputs(draw):
    kind = draw(st.sampled_from(["arm", "rigid"]))
    seed = draw(st.integers(0, 2**16))
    rounding = draw(st.sampled_from(ROUNDINGS))
    duplicates = draw(st.sampled_from(DUPLICATES))
    still = draw(st.booleans()) and draw(st.booleans())  # a quarter of the cases
    gaps = draw(st.sampled_from(GAPS))
    fraction = draw(st.floats(0.1, 0.5))
    rng = np.random.default_rng(seed)
    if gaps in GENERATOR_PATTERNS:
        X, labels, n_parts = _scene("arm", seed, gaps, fraction)
    else:
        X, labels, n_parts = _scene(kind, seed)
    if gaps not in ("none", *GENERATOR_PATTERNS):
        X = _lose(X, gaps, fraction, rng)
    X, labels = _edit(X, labels, rounding, duplicates, still, rng)
    return X, labels, n_parts


def _only_value_errors(run):
    """Run; a ValueError that names the problem is allowed, nothing else is.

    numpy's LinAlgError is a ValueError, but a singular solve on legal data
    is the failure this file exists to catch.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            run()
        except np.linalg.LinAlgError:
            raise
        except ValueError:
            pass


def _segmenter_steps(model, X):
    model.fit(X)
    model.predict(X)
    model.score(X)


@EXAMPLES
@given(exact_inputs())
def test_local_subspace_clustering(case):
    X, _, n_parts = case

    def run():
        model = LocalSubspaceClustering(n_parts, random_state=0)
        _segmenter_steps(model, X)
        model.transform(X)
        model.fit_transform(X)

    _only_value_errors(run)


@EXAMPLES
@given(exact_inputs())
def test_articulated_motion_clustering(case):
    X, _, n_parts = case
    _only_value_errors(lambda: _segmenter_steps(ArticulatedMotionClustering(n_parts, random_state=0), X))


@EXAMPLES
@given(exact_inputs())
def test_subspace_ransac(case):
    X, labels, _ = case

    def run():
        model = SubspaceRANSAC(random_state=0).fit(X, labels)
        model.transform(X)
        column = np.column_stack([X, labels])
        SubspaceRANSAC(random_state=0).fit_transform(column)

    _only_value_errors(run)


@EXAMPLES
@given(exact_inputs())
def test_kinematic_chain_estimator(case):
    X, _, n_parts = case
    _only_value_errors(lambda: _segmenter_steps(KinematicChainEstimator(n_parts, random_state=0), X))


# Less noise must never cost accuracy: the person with 30% of entries lost,
# exact, and the same tracks with noise. Fills err by several pixels, and on
# exact tracks those errors are the only residual there is.
LOSS_PATTERNS = ("tracks", "random", "klt")


def _lost_person(pattern, seed, noise=0.0):
    scene = make_articulated(
        "human", noise=0.0, missing_fraction=0.3, missing_pattern=pattern, random_state=seed
    )
    X = scene.X + noise * np.random.default_rng(seed).normal(size=scene.X.shape)
    return X, scene


def _rounded_person(pattern, seed):
    X, scene = _lost_person(pattern, seed)
    return np.round(X), scene


def _too_short(X, dim=4):
    """Tracks with no more observed coordinates than a subspace has dimensions."""
    return 2 * np.count_nonzero(~np.isnan(X[:, ::2]), axis=1) <= dim


@pytest.mark.parametrize("pattern", LOSS_PATTERNS)
@pytest.mark.parametrize(
    "tracks, most_rejected",
    # Judged on the filled rows, 20-58 of these 200 true tracks were
    # rejected exact and 9-39 at whole pixels (0.29 px of noise): the
    # complete tracks' residuals set the threshold, which every fill's
    # error exceeds. On what was observed, exact ones all fit, and only a
    # chance few rounded ones may not.
    [(_lost_person, 0), (_rounded_person, 6)],
    ids=["exact", "whole pixels"],
)
def test_ransac_keeps_the_tracks_it_can_tell(pattern, tracks, most_rejected):
    for seed in range(3):
        X, scene = tracks(pattern, seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            labels = SubspaceRANSAC(random_state=0).fit(X, scene.labels).labels_
        assert np.count_nonzero((labels < 0) & ~_too_short(X)) <= most_rejected


def test_observed_dimension_of_an_exact_rigid_part_with_gaps():
    # The fit of exact tracks leaves only its own precision as residual;
    # noise of that level on the fills alone read as structure (5-8).
    X, scene = _lost_person("tracks", 0)
    gaps = read_gaps(X)
    dims = [
        observed_dimension(
            gaps.filled[members], gaps.weights[members], gaps.filled[members], motion_dimension, base_dim=4
        )[0]
        for members in (scene.labels == k for k in range(10))
    ]
    assert dims == [4] * 10


def test_the_chain_of_the_exact_person_with_klt_losses():
    # 25.5% misclassified and a wrong chain when the rejector judged the
    # filled rows; 2.5% and the right chain now, as with 1 px of noise.
    X, scene = _lost_person("klt", 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(X)
    assert segmentation_error(scene.labels, model.labels_) <= 0.06
    assert chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"] == 1.0
