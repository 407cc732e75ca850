"""ArticulatedMotionClustering on linked parts."""

import numpy as np
import pytest

from skchain.cluster import ArticulatedMotionClustering
from skchain.cluster._articulated._k_subspaces import k_subspaces, total_residual
from skchain.cluster._articulated._neighbors import mean_image_distances
from skchain.datasets import make_articulated
from skchain.metrics import segmentation_error
from skchain.missing import ARTICULATED_SHARE, observed_total_residual, read_gaps


@pytest.mark.parametrize("noise", [0.0, 1.0])
def test_human_parts_are_recovered(noise):
    scene = make_articulated("human", noise=noise, random_state=1)
    model = ArticulatedMotionClustering(10, random_state=0).fit(scene.X)
    kept = model.labels_ >= 0
    # A few tracks near joints may fail the outlier test; the rest is exact.
    assert np.mean(kept) >= 0.98
    assert segmentation_error(scene.labels[kept], model.labels_[kept]) == 0.0
    assert model.affinity_matrix_.shape == (kept.sum(),) * 2
    assert model.neighborhood_ in [(10, 3.0), (12, 3.0), (15, 3.0), (15, 2.0), (20, 3.0)]
    assert len(model.subspaces_) == 10 and all(b.shape == (120, 4) for b in model.subspaces_)
    np.testing.assert_array_equal(model.predict(scene.X)[kept], model.labels_[kept])
    assert model.subspace_distances(scene.X).shape == (200, 10)


@pytest.mark.parametrize("noise", [0.5, 6.4])
def test_outlier_tracks_get_minus_one(noise):
    scene = make_articulated("human", noise=noise, outlier_fraction=0.1, random_state=2)
    model = ArticulatedMotionClustering(10, random_state=0).fit(scene.X)
    out = scene.labels < 0
    assert np.mean(model.labels_[out] == -1) >= 0.95
    assert np.mean(model.labels_[~out] == -1) <= 0.02
    assert np.median(model.outlier_scores_[~out]) == pytest.approx(1.0, abs=0.1)
    everyone = ArticulatedMotionClustering(10, outlier_threshold=None, random_state=0).fit(scene.X)
    assert np.all(everyone.labels_ >= 0)


def test_ensemble_keeps_the_smallest_residual():
    scene = make_articulated("arm", noise=2.0, random_state=2)
    full = ArticulatedMotionClustering(5, random_state=0).fit(scene.X)
    for pair in full.neighborhoods:
        single = ArticulatedMotionClustering(5, neighborhoods=[pair], random_state=0).fit(scene.X)
        assert full.residual_ <= single.residual_ + 1e-9


def test_with_gaps_the_ensemble_keeps_the_smallest_residual_of_the_observed_entries():
    # A fill made from image neighbors follows their parts, so on the filled
    # rows a wrong segmentation can fit best; the winner is judged on what
    # was seen. On this scene the filled rows' winner is another member.
    lost = {"missing_fraction": 0.3, "missing_pattern": "klt"}
    scene = make_articulated("human", noise=0.005, noise_units="extent", **lost, random_state=7)
    gaps = read_gaps(scene.X, dim=4, share=ARTICULATED_SHARE)
    rows, weights = gaps.filled[gaps.kept], gaps.weights[gaps.kept]

    def observed_cost(model):
        inliers = model.labels_[gaps.kept] >= 0
        labels = model.labels_[gaps.kept][inliers]
        return observed_total_residual(rows[inliers], weights[inliers], labels, 10, 4)

    full = ArticulatedMotionClustering(10, random_state=0).fit(scene.X)
    costs = [
        observed_cost(ArticulatedMotionClustering(10, neighborhoods=[pair], random_state=0).fit(scene.X))
        for pair in full.neighborhoods
    ]
    assert observed_cost(full) <= min(costs) + 1e-9
    assert segmentation_error(scene.labels, full.labels_) <= 0.03


def test_the_observed_residual_caches_each_segment_once():
    scene = make_articulated("arm", noise=1.0, missing_fraction=0.3, random_state=0)
    gaps = read_gaps(scene.X, dim=4, share=ARTICULATED_SHARE)
    rows, weights = gaps.filled[gaps.kept], gaps.weights[gaps.kept]
    labels = scene.labels[gaps.kept]
    moved = labels.copy()
    moved[np.flatnonzero(labels == 0)[:3]] = 1  # parts 2-4 stay as they are
    cache = {}
    for case in (labels, moved):
        plain = observed_total_residual(rows, weights, case, 5, 4)
        assert observed_total_residual(rows, weights, case, 5, 4, cache=cache) == plain
    assert len(cache) == 7


def test_the_observed_residual_of_complete_rows_is_the_total_residual():
    scene = make_articulated("arm", noise=1.0, random_state=0)
    weights = np.ones_like(scene.X)
    observed = observed_total_residual(scene.X, weights, scene.labels, 5, 4)
    best = total_residual(scene.X, scene.labels, 5, 4)
    # The fit's prior on the coefficients keeps it a little off the optimum.
    assert best - 1e-9 <= observed <= best * (1 + 1e-3)


def test_mean_image_distances():
    X = np.array([[0.0, 0.0, 0.0, 0.0], [3.0, 4.0, 6.0, 8.0]])
    np.testing.assert_allclose(mean_image_distances(X), [[0, 7.5], [7.5, 0]])


@pytest.mark.parametrize("n_tracks", [1, 63, 64, 65, 130])
def test_mean_image_distances_in_blocks_are_the_pairwise_means(n_tracks):
    # Blocks of rows against the columns from their first row on: every
    # pair, across block edges, must equal its direct mean, and the matrix
    # must be exactly symmetric.
    X = np.random.default_rng(n_tracks).normal(size=(n_tracks, 14)) * 50
    points = X.reshape(n_tracks, -1, 2)
    direct = np.linalg.norm(points[:, None] - points[None], axis=3).mean(axis=2)
    distances = mean_image_distances(X)
    np.testing.assert_allclose(distances, direct, rtol=1e-12, atol=1e-9)
    np.testing.assert_array_equal(distances, distances.T)


def test_k_subspaces_reseeds_a_starved_segment():
    scene = make_articulated("arm", random_state=3)
    merged = np.where(scene.labels == 4, 3, scene.labels)  # parts 3 and 4 merged
    fixed, _ = k_subspaces(scene.X, merged, 5, 4)
    assert np.bincount(fixed).min() > 5  # the starved segment came back
    fixed, _ = k_subspaces(scene.X, fixed, 5, 4, leave_one_out=True)
    assert segmentation_error(scene.labels, fixed) < segmentation_error(scene.labels, merged) / 2


def _k_subspaces_refitting_every_round(X, labels, n_clusters, dim, leave_one_out):
    """k-subspaces as written before segments kept their fits: every segment refitted every round."""
    from skchain.cluster._articulated._k_subspaces import reseed_starved, segment_basis
    from skchain.subspace import LOO_MAX_ROWS, distances_to_subspaces, leave_one_out_residuals

    for _ in range(30):
        distances = np.full((X.shape[0], n_clusters), np.inf)
        for k in range(n_clusters):
            members = np.flatnonzero(labels == k)
            if members.size <= dim + 1:
                distances[members] = np.inf
                distances[members, k] = 0.0
                continue
            distances[:, k] = distances_to_subspaces(X, [segment_basis(X[members], dim)])[:, 0]
            if leave_one_out and members.size <= LOO_MAX_ROWS:
                distances[members, k] = leave_one_out_residuals(X[members], dim)
        new = reseed_starved(X, distances.argmin(axis=1), distances, n_clusters, dim)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels


@pytest.mark.parametrize("leave_one_out", [False, True])
def test_k_subspaces_refits_only_the_segments_a_round_changed(monkeypatch, leave_one_out):
    from skchain.cluster._articulated import _k_subspaces

    scene = make_articulated("human", noise=0.01, noise_units="extent", random_state=2)
    rng = np.random.default_rng(0)
    start = np.where(
        rng.random(len(scene.labels)) < 0.3, rng.integers(0, 10, len(scene.labels)), scene.labels
    )
    expected = _k_subspaces_refitting_every_round(scene.X, start, 10, 4, leave_one_out)
    fits = []
    original = _k_subspaces.segment_basis
    monkeypatch.setattr(
        _k_subspaces, "segment_basis", lambda rows, dim: fits.append(1) or original(rows, dim)
    )
    labels, n_iter = k_subspaces(scene.X, start, 10, 4, leave_one_out=leave_one_out)
    np.testing.assert_array_equal(labels, expected)
    assert n_iter >= 3
    # Rounds after the first refit only the segments whose members moved.
    assert len(fits) < 10 * n_iter


# A segment with more rows than 4 x its columns takes its basis from the Gram
# matrix and its leave-one-out residuals from an SVD; a shorter one, both from one SVD.
@pytest.mark.parametrize("n_frames, n_points", [(60, 60), (12, 120)])
def test_a_segments_distances_take_one_svd_and_equal_two(n_frames, n_points):
    from skchain.cluster._articulated._k_subspaces import _segment_distances, segment_basis
    from skchain.subspace import distances_to_subspaces, leave_one_out_residuals

    scene = make_articulated("human", n_frames=n_frames, n_points=n_points, noise=1.0, random_state=0)
    members = np.flatnonzero(scene.labels == 3)
    expected = distances_to_subspaces(scene.X, [segment_basis(scene.X[members], 4)])[:, 0]
    expected[members] = leave_one_out_residuals(scene.X[members], 4)
    np.testing.assert_array_equal(_segment_distances(scene.X, members, 4, True), expected)


@pytest.mark.parametrize(
    "X, params, match",
    [
        (np.ones((10, 5)), {}, "even number"),
        (np.ones((3, 4)), {"n_clusters": 5}, "exceeds the number of samples"),
        (np.ones((10, 4)), {"neighborhoods": [(0, 3.0)]}, "neighborhoods"),
        (np.ones((10, 4)), {"neighborhoods": []}, "neighborhoods"),
        (np.full((10, 4), np.nan), {}, "NaN"),
    ],
)
def test_bad_input(X, params, match):
    with pytest.raises(ValueError, match=match):
        ArticulatedMotionClustering(**params).fit(X)


def test_too_few_tracks_per_part_and_no_motion():
    scene = make_articulated("arm", n_points=5, random_state=0)
    with pytest.raises(ValueError, match="each part needs at least 6"):
        ArticulatedMotionClustering(5, outlier_threshold=None).fit(scene.X)
    with pytest.raises(ValueError, match="no motion"):
        ArticulatedMotionClustering(2).fit(np.zeros((30, 10)))


def test_a_segment_too_small_to_fit_is_not_dissolved():
    scene = make_articulated("arm", random_state=4)
    labels = scene.labels.copy()
    labels[:5] = 5  # a 5-row segment: too few for a checked 4-D fit
    out, _ = k_subspaces(scene.X, labels, 6, 4)
    # Its rows are never sent to segment 0 wholesale; it is kept or reseeded.
    assert np.bincount(out, minlength=6).min() >= 5


def test_trajectory_estimators_behave_like_sklearn_estimators_on_even_columns():
    # What the estimator checks xfailed for odd column counts test, here on
    # trajectories: dtypes, input left untouched, parameters untouched,
    # predict invariant to batching and to row order, pickling.
    import pickle

    from sklearn.base import clone

    from skchain import KinematicChainEstimator

    scene = make_articulated("arm", noise=0.5, random_state=6)
    X = scene.X.copy()
    for estimator in (
        ArticulatedMotionClustering(5, random_state=0),
        KinematicChainEstimator(5, random_state=0),
    ):
        params = estimator.get_params()
        model = clone(estimator).fit(X)
        np.testing.assert_array_equal(X, scene.X)
        assert estimator.get_params() == params
        for dtype in (np.float32, np.int64):
            other = clone(estimator).fit(np.round(X).astype(dtype))
            assert segmentation_error(model.labels_, other.labels_) <= 0.05
        full = model.predict(X)
        np.testing.assert_array_equal(np.concatenate([model.predict(X[:40]), model.predict(X[40:])]), full)
        order = np.random.default_rng(0).permutation(X.shape[0])
        np.testing.assert_array_equal(model.predict(X[order]), full[order])
        np.testing.assert_array_equal(pickle.loads(pickle.dumps(model)).predict(X), full)
        np.testing.assert_array_equal(model.predict(np.asfortranarray(X)), full)


@pytest.mark.parametrize("graph", ["dense", "sparse"])
def test_threads_do_not_change_the_result(graph):
    scene = make_articulated("arm", noise=1.0, random_state=0)
    fits = [
        ArticulatedMotionClustering(5, affinity_graph=graph, random_state=0, n_jobs=n_jobs).fit(scene.X)
        for n_jobs in (1, 2)
    ]
    np.testing.assert_array_equal(fits[0].labels_, fits[1].labels_)
    assert fits[0].neighborhood_ == fits[1].neighborhood_
    assert fits[0].residual_ == pytest.approx(fits[1].residual_)


def test_a_random_state_instance_gives_one_result_with_or_without_threads():
    scene = make_articulated("arm", noise=1.0, random_state=0)
    fits = [
        ArticulatedMotionClustering(5, random_state=np.random.RandomState(3), n_jobs=n_jobs).fit(scene.X)
        for n_jobs in (1, 2)
    ]
    np.testing.assert_array_equal(fits[0].labels_, fits[1].labels_)


def test_total_residual_of_a_tall_segment_is_free_of_cancellation():
    # Rows far from the origin, near a 4-dimensional subspace: the small
    # residual is lost if it is formed as a difference of squared norms.
    rng = np.random.default_rng(7)
    rows = 1e6 * rng.normal(size=(500, 4)) @ np.linalg.qr(rng.normal(size=(12, 4)))[0].T
    rows += 1e-3 * rng.normal(size=rows.shape)
    exact = float(np.sum(np.linalg.svd(rows, compute_uv=False)[4:] ** 2))
    total = total_residual(rows, np.zeros(len(rows), dtype=int), 1, 4)
    assert total == pytest.approx(exact, rel=1e-6)


@pytest.mark.parametrize("graph", ["dense", "sparse"])
def test_threads_do_not_change_the_segmentation(graph):
    X = make_articulated("human", n_points=30, noise=1.0, random_state=3).X
    serial = ArticulatedMotionClustering(10, affinity_graph=graph, random_state=0).fit(X)
    threaded = ArticulatedMotionClustering(10, affinity_graph=graph, random_state=0, n_jobs=2).fit(X)
    np.testing.assert_array_equal(threaded.labels_, serial.labels_)
    assert threaded.neighborhood_ == serial.neighborhood_
    assert threaded.residual_ == pytest.approx(serial.residual_, rel=1e-12)


@pytest.mark.parametrize("noise", [1.0, 0.0])
@pytest.mark.parametrize("block_entries", [2**18, 2**9])
@pytest.mark.parametrize("n_parts", [5, 2])  # a fifth or a half of the pairs cancel
def test_residuals_to_models_match_the_explicit_residuals(noise, block_entries, n_parts, monkeypatch):
    # The difference of squared norms cancels for rows in their own part's
    # model; noise-free tracks put every such pair at the rounding level,
    # where the explicit residual must be taken instead (pair by pair, or a
    # whole block of models where most pairs cancel).
    from skchain.cluster._articulated import _residuals
    from skchain.subspace import gram_basis, residuals_to_subspace

    monkeypatch.setattr(_residuals, "CACHE_BLOCK_ENTRIES", block_entries)
    scene = make_articulated("arm", noise=noise, random_state=0)
    keep = scene.labels < n_parts
    X, labels = scene.X[keep], scene.labels[keep]
    models = [k for k in range(n_parts) for _ in range(3)]
    bases = np.stack([gram_basis(X[labels == k][:12], 4) for k in models])
    sq_norms = np.einsum("ij,ij->i", X, X)
    found = _residuals.squared_residuals_to_models(X, bases, sq_norms)
    explicit = np.stack([np.sum(residuals_to_subspace(X, basis) ** 2, axis=1) for basis in bases])
    own = found[np.asarray(models)[:, None] == labels[None, :]]
    if noise == 0:
        assert np.all(own <= 1e-20 * sq_norms.max())
    np.testing.assert_allclose(found, explicit, rtol=1e-5, atol=1e-18 * sq_norms.max())
