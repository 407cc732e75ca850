"""The unsupervised score's likelihood (skchain.scoring) and the number of parts it picks."""

import numpy as np
import pytest
from sklearn.model_selection import GridSearchCV, KFold

from skchain import KinematicChainEstimator, LocalSubspaceClustering
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated
from skchain.scoring import (
    density_penalty,
    fit_part_densities,
    mixture_log_likelihood,
    part_coefficients,
)

FOLDS = KFold(3, shuffle=True, random_state=0)


def test_a_gappy_row_gets_the_coefficients_of_its_complete_self():
    rng = np.random.default_rng(0)
    basis = np.linalg.qr(rng.normal(size=(40, 4)))[0]
    rows = rng.normal(size=(5, 4)) @ basis.T
    gappy = rows.copy()
    gappy[:, 10:30] = np.nan
    full, full_energy, full_seen, full_log_det = part_coefficients(rows, basis)
    seen, energy, n_observed, log_det = part_coefficients(gappy, basis)
    np.testing.assert_allclose(seen, full, atol=1e-8)
    np.testing.assert_allclose(energy, 0.0, atol=1e-12)
    assert full_seen.tolist() == [40] * 5 and n_observed.tolist() == [20] * 5
    np.testing.assert_allclose(full_energy, 0.0, atol=1e-12)
    # A complete row maps its coefficients isometrically; half the frames
    # shrink the basis's Gram matrix, whose log-determinant is then negative.
    np.testing.assert_allclose(full_log_det, 0.0)
    assert np.all(log_det < 0)


def test_the_leverage_correction_brings_held_out_residuals_to_the_noise():
    # A 4-dimensional part of 16 rows in 120 dimensions: a held-out row's
    # residual carries the fitted subspace's error, about 1 + 4/16 times the
    # noise; divided by 1 + its leverage, it is the noise again.
    rng = np.random.default_rng(1)
    n_features, dim, n_rows, noise = 120, 4, 16, 0.1
    basis = np.linalg.qr(rng.normal(size=(n_features, dim)))[0]

    def draw(n):
        return rng.normal(scale=10.0, size=(n, dim)) @ basis.T + rng.normal(scale=noise, size=(n, n_features))

    train = draw(n_rows)
    fitted = np.linalg.svd(train, full_matrices=False)[2][:dim].T
    densities = fit_part_densities(train, np.zeros(n_rows, dtype=int), [fitted])
    assert densities.noise_variance == pytest.approx(noise**2, rel=0.1)
    coefficients, energy, _, _ = part_coefficients(draw(4000), fitted)
    leverage = np.einsum("ij,jk,ik->i", coefficients, densities.inverse_grams[0], coefficients)
    per_coordinate = energy / (n_features - dim)
    assert per_coordinate.mean() / noise**2 > 1.15
    assert (per_coordinate / (1 + leverage)).mean() / noise**2 == pytest.approx(1.0, abs=0.05)


def test_outliers_fall_to_the_background_not_to_minus_infinity():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    model = KinematicChainEstimator(5, random_state=0).fit(scene.X)
    far = scene.X[:3] + np.random.default_rng(0).normal(scale=1e3, size=scene.X[:3].shape)
    rows = model._score_rows(far)
    log_likelihood = mixture_log_likelihood(rows, model._part_densities)
    assert np.all(np.isfinite(log_likelihood))
    assert np.all(
        log_likelihood < mixture_log_likelihood(model._score_rows(scene.X[:3]), model._part_densities)
    )


def _cross_validated(X, labels):
    scores = []
    for train, test in FOLDS.split(X):
        column = np.column_stack([X[train], labels[train]])
        model = KinematicChainEstimator(segmenter="precomputed", random_state=0).fit(column)
        scores.append(model.score(np.column_stack([X[test], labels[test]])))
    return np.mean(scores)


def test_the_true_parts_score_above_a_merged_pair_and_a_split_part():
    person = make_articulated("human", noise=1.0, random_state=0)
    truth = person.labels
    parent, child = next(iter(person.chains[0].edges))
    merged = np.where(truth == child, parent, truth)
    members = np.flatnonzero(truth == 0)
    x = np.nanmean(person.X[members, 0::2], axis=1)
    split = truth.copy()
    split[members[x > np.median(x)]] = truth.max() + 1
    scores = {
        name: _cross_validated(person.X, labels)
        for name, labels in (("truth", truth), ("merged", merged), ("split", split))
    }
    assert scores["truth"] > scores["merged"]
    assert scores["truth"] > scores["split"]


def test_grid_search_with_the_unlabeled_score_finds_the_person_s_ten_parts():
    # Issue 17: with the score before this likelihood, the search picked
    # the fewest parts offered (8), since two merged linked parts fit a
    # subspace barely larger than each. Rows of make_articulated come sorted
    # by part, so the folds are shuffled: unshuffled ones would hold out
    # whole parts the fit never saw.
    person = make_articulated("human", noise=1.0, random_state=0)
    search = GridSearchCV(KinematicChainEstimator(random_state=0), {"n_clusters": [9, 10, 11]}, cv=FOLDS)
    search.fit(person.X)
    assert search.best_params_["n_clusters"] == 10


@pytest.mark.parametrize(
    "make",
    [
        lambda: KinematicChainEstimator(5, random_state=0),
        lambda: ArticulatedMotionClustering(5, random_state=0),
        lambda: LocalSubspaceClustering(5, random_state=0),
    ],
    ids=["chain", "articulated", "local"],
)
@pytest.mark.parametrize("gaps", [False, True], ids=["complete", "gappy"])
def test_the_score_is_finite_on_exact_and_gappy_tracks(make, gaps):
    scene = make_articulated("arm", noise=0.0, random_state=0, **({"missing_fraction": 0.2} if gaps else {}))
    model = make().fit(scene.X)
    assert np.isfinite(model.score(scene.X))


def test_segment_numbers_do_not_change_the_score():
    # The chain estimator's labels are segment labels (segments_), which
    # need not run 0..n-1; the score must pair each with its own subspace.
    scene = make_articulated("arm", noise=0.5, random_state=0)
    scores = []
    for labels in (scene.labels, 10 * scene.labels + 10):
        model = KinematicChainEstimator(segmenter="precomputed", random_state=0)
        model.fit(np.column_stack([scene.X, labels]))
        scores.append(model.score(np.column_stack([scene.X, labels])))
    assert scores[0] == pytest.approx(scores[1])


def test_the_penalty_grows_with_the_parts():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    penalties = [
        density_penalty(KinematicChainEstimator(k, random_state=0).fit(scene.X)._part_densities)
        for k in (3, 5)
    ]
    assert 0 < penalties[0] < penalties[1]
