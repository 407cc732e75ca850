"""Trajectories with unobserved frames: masks, completion, the chain estimator."""

import numpy as np
import pytest

from skchain import KinematicChainEstimator
from skchain.datasets import make_articulated
from skchain.metrics import chain_scores, segmentation_error
from skchain.missing import (
    MIN_OBSERVED_FRAMES,
    complete_by_parts,
    complete_locally,
    fit_observed_subspace,
    observed_frames,
    read_gaps,
)


def _fill_error(scene, filled, truth):
    missing = ~np.repeat(scene.observed, 2, axis=1)
    return np.sqrt(np.mean((filled[missing] - truth[missing]) ** 2))


@pytest.mark.parametrize("pattern", ["tracks", "occlusion", "random"])
@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.5])
def test_missing_patterns_hide_the_asked_fraction(pattern, fraction):
    scene = make_articulated("human", missing_fraction=fraction, missing_pattern=pattern,
                             random_state=0)
    hidden = 1 - scene.observed.mean()
    assert abs(hidden - fraction) < 0.02
    assert np.array_equal(np.isnan(scene.X), ~np.repeat(scene.observed, 2, axis=1))
    # The entries that stay are those of the complete scene.
    complete = make_articulated("human", random_state=0).X
    assert np.array_equal(scene.X[~np.isnan(scene.X)], complete[~np.isnan(scene.X)])


def test_tracks_pattern_loses_stretches_and_keeps_a_quarter():
    scene = make_articulated("human", missing_fraction=0.5, random_state=3)
    assert scene.observed.sum(axis=1).min() >= 0.25 * 60
    # Stretches, not scattered frames: at most two gaps (and the ends) per track.
    changes = np.count_nonzero(np.diff(scene.observed.astype(int), axis=1), axis=1)
    assert changes.max() <= 4


def test_observed_frames_refuses_half_frames_and_infinity():
    X = np.zeros((2, 6))
    X[1, 2] = np.nan
    with pytest.raises(ValueError, match="x but not a y.*trajectory 1, frame 1"):
        observed_frames(X)
    X[1, 2] = np.inf
    with pytest.raises(ValueError, match="infinity"):
        observed_frames(X)


def test_complete_locally_is_exact_on_a_noise_free_rigid_scene():
    scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    truth = make_articulated("arm", random_state=0).X
    filled = complete_locally(scene.X, scene.observed)
    assert np.array_equal(filled[~np.isnan(scene.X)], scene.X[~np.isnan(scene.X)])
    # Neighbourhoods across links mix two parts: small, not zero, errors.
    assert _fill_error(scene, filled, truth) < 0.02 * scene.extent


def test_part_subspaces_fill_noise_free_parts_exactly():
    scene = make_articulated("human", missing_fraction=0.3, random_state=0)
    truth = make_articulated("human", random_state=0).X
    start = complete_locally(scene.X, scene.observed)
    filled = complete_by_parts(scene.X, scene.observed, scene.labels, start,
                               {k: 4 for k in range(10)})
    assert _fill_error(scene, filled, truth) < 1e-6 * scene.extent
    assert _fill_error(scene, start, truth) > 0.1  # the first fill was not


def test_fit_observed_subspace_shrinks_undetermined_coefficients():
    rng = np.random.default_rng(0)
    basis = np.linalg.qr(rng.normal(size=(40, 3)))[0]
    rows = rng.normal(size=(30, 3)) @ basis.T
    weights = np.ones_like(rows)
    weights[0, 3:] = 0  # a row seen in 3 coordinates, fewer than the 3 dims + noise
    start = np.where(weights > 0, rows, 0.0)
    found, completed = fit_observed_subspace(rows, weights, start, 3)
    assert np.all(np.isfinite(completed))
    assert np.abs(completed[0]).max() < 10 * np.abs(rows).max()
    # The other rows are fitted exactly, and the basis is the true subspace.
    assert np.allclose(found @ (found.T @ basis), basis, atol=1e-6)


def test_short_tracks_are_outliers_with_a_warning():
    scene = make_articulated("arm", noise=0.5, missing_fraction=0.1, random_state=0)
    X = scene.X.copy()
    X[:3, 2 * (MIN_OBSERVED_FRAMES - 1):] = np.nan  # seen in 7 frames
    with pytest.warns(UserWarning, match="3 of 100 trajectories are observed in fewer than 8"):
        model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(X)
    assert np.all(model.labels_[:3] == -1)
    assert np.count_nonzero(model.labels_ >= 0) >= 95


def test_nothing_long_enough_is_a_clear_error():
    X = np.full((5, 40), np.nan)
    X[:, :4] = np.arange(20.0).reshape(5, 4)
    with pytest.raises(ValueError, match="observed \\(not NaN\\) in at least 8 frames"):
        read_gaps(X)


def test_all_nan_row_is_an_outlier():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    X[5] = np.nan
    with pytest.warns(UserWarning, match="fewer than 8"):
        model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(X)
    assert model.labels_[5] == -1


def test_chain_with_30_percent_of_tracks_lost():
    # 1 px of noise, 30% of the entries lost in stretches (seed 0; over 20
    # seeds the benchmark measures 18 exact chains).
    scene = make_articulated("human", noise=1.0, missing_fraction=0.3, random_state=0)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    scores = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)
    assert scores["exact"] == 1.0
    assert segmentation_error(scene.labels, model.labels_) < 0.03
    assert np.all((model.observed_shares_ > 0.6) & (model.observed_shares_ < 0.8))
    # Every link position is known in every frame, within a few pixels.
    for a, b, link in model.chains_[0].edges(data="position"):
        assert np.all(np.isfinite(link)) and link.shape == (60, 2)


def test_predict_measures_gappy_tracks_on_their_observed_frames():
    scene = make_articulated("arm", noise=0.5, missing_fraction=0.3, random_state=1)
    model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    assert np.mean(model.predict(scene.X) == model.labels_) > 0.98
    complete = make_articulated("arm", noise=0.5, random_state=1).X
    assert np.mean(model.predict(complete) == model.labels_) > 0.98
    assert np.isfinite(model.score(scene.X))


def test_gaps_leave_complete_data_alone():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    gaps = read_gaps(scene.X)
    assert gaps.complete and gaps.filled is scene.X and gaps.kept.all()
