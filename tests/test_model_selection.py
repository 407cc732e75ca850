"""Grid search, scores, inductive predict, persistence and seeding."""

import pickle

import joblib
import numpy as np
import pytest
from sklearn.base import clone
from sklearn.metrics import make_scorer
from sklearn.model_selection import GridSearchCV, KFold, cross_val_score

from skchain import KinematicChainEstimator, LocalSubspaceClustering, SubspaceRANSAC
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated, make_rigid_motions
from skchain.metrics import (
    make_chain_scorer,
    outlier_recall,
    segmentation_accuracy,
    segmentation_error,
)

CV = KFold(3, shuffle=True, random_state=0)


@pytest.mark.parametrize("n_motions", [2, 3, 5])
def test_unsupervised_score_finds_the_number_of_rigid_motions(n_motions):
    X = make_rigid_motions(n_motions, noise=1.0, random_state=0)[0]
    search = GridSearchCV(
        LocalSubspaceClustering(random_state=0), {"n_clusters": list(range(2, 8))}, cv=CV
    ).fit(X)
    assert search.best_params_["n_clusters"] == n_motions


@pytest.mark.parametrize("subspace_dim", ["auto", 4])
def test_unsupervised_score_finds_the_number_of_rigid_parts_of_an_arm(subspace_dim):
    # With "auto", a merged pair of linked parts is one part of a larger
    # dimension; the score's leverage correction makes it pay for that.
    scene = make_articulated("arm", noise=1.0, random_state=0)
    search = GridSearchCV(
        KinematicChainEstimator(subspace_dim=subspace_dim, random_state=0),
        {"n_clusters": [3, 4, 5, 6, 7]},
        cv=CV,
    ).fit(scene.X)
    assert search.best_params_["n_clusters"] == 5


def test_supervised_score_is_the_segmentation_accuracy():
    scene = make_articulated("arm", noise=0.5, random_state=1)
    model = KinematicChainEstimator(5, random_state=0).fit(scene.X)
    expected = segmentation_accuracy(scene.labels, model.predict(scene.X))
    assert model.score(scene.X, scene.labels) == pytest.approx(expected)
    scores = cross_val_score(KinematicChainEstimator(5, random_state=0), scene.X, scene.labels, cv=CV)
    assert np.all(scores >= 0.9)


def test_scorers_from_metrics_drive_grid_search():
    scene = make_articulated("arm", noise=0.5, random_state=2)
    search = GridSearchCV(
        KinematicChainEstimator(random_state=0),
        {"n_clusters": [4, 5, 6]},
        scoring={
            "accuracy": make_scorer(segmentation_accuracy),
            "chain": make_chain_scorer(scene.chains, "exact"),
        },
        refit="chain",
        cv=CV,
    ).fit(scene.X, scene.labels)
    assert search.best_params_["n_clusters"] == 5
    results = search.cv_results_
    assert results["mean_test_chain"][1] == 1.0
    assert results["mean_test_accuracy"][1] >= 0.95


def test_predict_marks_new_outliers():
    scene = make_articulated("human", noise=0.5, outlier_fraction=0.1, random_state=3)
    inliers = scene.labels >= 0
    model = KinematicChainEstimator(10, random_state=0).fit(scene.X[inliers])
    predicted = model.predict(scene.X)
    assert outlier_recall(scene.labels, predicted) >= 0.9
    assert segmentation_error(scene.labels[inliers], predicted[inliers]) <= 0.02
    assert np.mean(predicted[inliers] == -1) <= 0.02


def test_held_out_trajectories_are_predicted():
    # Cross-validation over trajectories means something: a part's held-out
    # tracks go to the part their training siblings formed.
    scene = make_articulated("human", noise=1.0, random_state=4)
    train = np.arange(scene.X.shape[0]) % 3 != 0
    model = KinematicChainEstimator(10, random_state=0).fit(scene.X[train])
    assert segmentation_error(scene.labels[~train], model.predict(scene.X[~train])) <= 0.05


def _fitted_models():
    scene = make_articulated("arm", noise=0.5, random_state=5)
    X, y = scene.X, scene.labels
    return X, [
        LocalSubspaceClustering(5, random_state=0).fit(X),
        ArticulatedMotionClustering(5, random_state=0).fit(X),
        SubspaceRANSAC(random_state=0).fit(X, y),
        KinematicChainEstimator(5, random_state=0).fit(X),
    ]


def _outputs(model, X):
    return model.transform(X) if isinstance(model, SubspaceRANSAC) else model.predict(X)


@pytest.mark.parametrize("round_trip", ["pickle", "joblib"])
def test_fitted_models_round_trip(round_trip, tmp_path):
    X, models = _fitted_models()
    for model in models:
        if round_trip == "pickle":
            again = pickle.loads(pickle.dumps(model))
        else:
            path = tmp_path / f"{type(model).__name__}.joblib"
            joblib.dump(model, path)
            again = joblib.load(path)
        np.testing.assert_array_equal(_outputs(again, X), _outputs(model, X))
        np.testing.assert_array_equal(again.labels_, model.labels_)
        if isinstance(model, KinematicChainEstimator):
            assert again.score(X) == model.score(X)
            for got, want in zip(again.chains_, model.chains_):
                assert dict(got.nodes(data="dim")) == dict(want.nodes(data="dim"))
                for a, b, edge in want.edges(data=True):
                    assert got.edges[a, b]["type"] == edge["type"]
                    np.testing.assert_array_equal(got.edges[a, b]["position"], edge["position"])


def test_clone_is_unfitted_and_refits_the_same():
    X, models = _fitted_models()
    for model in models:
        fresh = clone(model)
        assert not hasattr(fresh, "labels_")
        args = (X, model.labels_) if isinstance(model, SubspaceRANSAC) else (X,)
        np.testing.assert_array_equal(fresh.fit(*args).labels_, model.fit(*args).labels_)


def test_same_seed_same_result_and_no_global_random_state():
    scene = make_articulated("human", noise=1.0, random_state=6)
    # numpy's legacy global state is what this test watches.
    state = np.random.get_state()  # noqa: NPY002
    first = KinematicChainEstimator(10, random_state=0).fit(scene.X)
    after = np.random.get_state()  # noqa: NPY002
    assert state[0] == after[0] and np.array_equal(state[1], after[1]) and state[2:] == after[2:]
    np.random.seed(12345)  # noqa: NPY002 (must not matter)
    second = KinematicChainEstimator(10, random_state=0).fit(scene.X)
    np.testing.assert_array_equal(first.labels_, second.labels_)
    assert sorted(first.chains_[0].edges) == sorted(second.chains_[0].edges)


def test_n_jobs_does_not_change_the_segmentation():
    X = make_rigid_motions(3, noise=1.0, random_state=7)[0]
    serial = LocalSubspaceClustering(3, random_state=0, n_jobs=1).fit(X)
    parallel = LocalSubspaceClustering(3, random_state=0, n_jobs=2).fit(X)
    np.testing.assert_array_equal(serial.labels_, parallel.labels_)


@pytest.mark.parametrize("n_motions", [2, 4, 7])
def test_auto_number_of_rigid_motions(n_motions):
    X = make_rigid_motions(n_motions, noise=1.0, random_state=8)[0]
    model = LocalSubspaceClustering("auto", max_clusters=10, random_state=0).fit(X)
    assert model.n_clusters_ == n_motions
    assert model.labels_.max() == n_motions - 1


def test_auto_number_of_articulated_parts():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    segmenter = ArticulatedMotionClustering("auto", random_state=0).fit(scene.X)
    assert segmenter.n_clusters_ == 5
    model = KinematicChainEstimator("auto", random_state=0).fit(scene.X)
    assert model.segments_.size == 5
    assert make_chain_scorer(scene.chains, "exact")(model, scene.X, scene.labels) == 1.0


def test_fixed_number_is_recorded_too():
    X = make_rigid_motions(3, noise=1.0, random_state=0)[0]
    assert LocalSubspaceClustering(3, random_state=0).fit(X).n_clusters_ == 3


def test_the_chain_estimator_fits_with_its_defaults():
    # scikit-learn's checks and users construct it with no argument.
    assert KinematicChainEstimator().n_clusters == "auto"
    scene = make_articulated("arm", noise=0.5, random_state=0)
    model = KinematicChainEstimator(random_state=0).fit(scene.X)
    assert model.segmenter_.n_clusters_ >= 2
    assert model.segments_.size >= 2 and sum(chain.number_of_nodes() for chain in model.chains_) >= 2
