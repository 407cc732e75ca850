"""The segment column: the paper's steps as a scikit-learn Pipeline."""

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.impute import SimpleImputer
from sklearn.model_selection import GridSearchCV, KFold
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import FunctionTransformer

from skchain import (
    ArticulatedMotionClustering,
    KinematicChainEstimator,
    LocalSubspaceClustering,
    SubspaceRANSAC,
)
from skchain.datasets import make_articulated


@pytest.fixture(scope="module")
def person():
    return make_articulated("human", noise=0.5, random_state=0)


def _paper_pipeline(**chain_params):
    return Pipeline(
        [
            ("segment", LocalSubspaceClustering(n_clusters=10, random_state=0)),
            ("reject", SubspaceRANSAC(random_state=0)),
            ("chain", KinematicChainEstimator(segmenter="precomputed", **chain_params)),
        ]
    )


def _chain_summary(model):
    return [
        sorted((min(a, b), max(a, b), t) for a, b, t in chain.edges(data="type")) for chain in model.chains_
    ]


def test_pipeline_equals_meta_estimator(person):
    pipe = _paper_pipeline().fit(person.X)
    meta = KinematicChainEstimator(
        segmenter=LocalSubspaceClustering(n_clusters=10, random_state=0),
        outlier_rejector=SubspaceRANSAC(random_state=0),
    ).fit(person.X)
    np.testing.assert_array_equal(pipe[-1].labels_, meta.labels_)
    assert _chain_summary(pipe[-1]) == _chain_summary(meta)
    for got, want in zip(pipe[-1].chains_, meta.chains_):
        for a, b, edge in want.edges(data=True):
            np.testing.assert_allclose(got.edges[a, b]["position"], edge["position"])
    np.testing.assert_allclose(pipe[-1].proximity_, meta.proximity_)


def test_segment_column_is_named_and_visible_in_pandas(person):
    pytest.importorskip("pandas")
    steps = Pipeline(_paper_pipeline().steps[:2]).set_output(transform="pandas")
    frame = steps.fit_transform(person.X)
    assert list(frame.columns[:2]) == ["x0", "x1"]
    assert frame.columns[-1] == "segment"
    assert frame.shape == (person.X.shape[0], person.X.shape[1] + 1)
    np.testing.assert_array_equal(frame["segment"], steps[-1].labels_)
    # The chain step reads the named column from a DataFrame as it does from
    # an array.
    from_frame = KinematicChainEstimator(segmenter="precomputed").fit(frame)
    from_array = KinematicChainEstimator(segmenter="precomputed").fit(frame.to_numpy())
    np.testing.assert_array_equal(from_frame.labels_, from_array.labels_)
    assert list(from_frame.feature_names_in_[-2:]) == ["x119", "segment"]


def test_fit_transform_appends_labels_and_transform_appends_predict(person):
    segmenter = LocalSubspaceClustering(n_clusters=10, random_state=0)
    out = segmenter.fit_transform(person.X)
    np.testing.assert_array_equal(out[:, :-1], person.X)
    np.testing.assert_array_equal(out[:, -1], segmenter.labels_)
    np.testing.assert_array_equal(segmenter.transform(person.X)[:, -1], segmenter.predict(person.X))
    assert segmenter.get_feature_names_out()[-1] == "segment"


def test_ransac_transform_reproduces_its_labels_from_the_column(person):
    with_column = LocalSubspaceClustering(n_clusters=10, random_state=0).fit_transform(person.X)
    ransac = SubspaceRANSAC(random_state=0)
    out = ransac.fit_transform(with_column)
    assert ransac.segment_source_ == "column"
    assert out.shape == with_column.shape
    np.testing.assert_array_equal(out[:, -1], ransac.labels_)
    np.testing.assert_array_equal(ransac.transform(with_column), out)
    # The names pass through: the column is updated, not appended again.
    assert ransac.get_feature_names_out()[-1] == "segment"
    assert len(ransac.get_feature_names_out()) == with_column.shape[1]


def test_ransac_column_mode_marks_far_rows():
    scene = make_articulated("arm", noise=0.5, outlier_fraction=0.1, random_state=0)
    labels = np.where(scene.labels < 0, 0, scene.labels)
    out = SubspaceRANSAC(random_state=0).fit_transform(np.column_stack([scene.X, labels]))
    assert np.all(out[scene.labels < 0, -1] == -1)
    assert np.mean(out[scene.labels >= 0, -1] == scene.labels[scene.labels >= 0]) >= 0.95


def test_pipeline_fitted_with_y_needs_the_column_asked_for(person):
    # Pipeline passes y to every step: the RANSAC step would segment by it.
    with pytest.raises(ValueError, match="segments='column'"):
        _paper_pipeline().fit(person.X, person.labels)
    pipe = _paper_pipeline().set_params(reject__segments="column").fit(person.X, person.labels)
    np.testing.assert_array_equal(pipe[-1].labels_, _paper_pipeline().fit(person.X)[-1].labels_)


def test_nested_parameters_reach_grid_search(person):
    meta = KinematicChainEstimator(
        segmenter=LocalSubspaceClustering(n_clusters=10, random_state=0),
        outlier_rejector=SubspaceRANSAC(random_state=0),
    )
    params = meta.get_params()
    assert params["segmenter__n_neighbors"] == 8
    assert params["outlier_rejector__residual_threshold"] is None
    meta.set_params(segmenter__n_neighbors=6)
    assert meta.segmenter.n_neighbors == 6
    search = GridSearchCV(
        meta, {"segmenter__n_neighbors": [6, 10]}, cv=KFold(2, shuffle=True, random_state=0)
    ).fit(person.X)
    assert search.best_params_["segmenter__n_neighbors"] in (6, 10)
    scores = search.cv_results_["mean_test_score"]
    assert np.all(np.isfinite(scores)) and scores[0] != scores[1]
    # On every training fold the Pipeline and the meta-estimator fit the
    # same segments and the same chain. Their held-out chain scores need
    # not agree: the Pipeline labels new rows by the rejector's thresholds,
    # the meta-estimator by its parts' member radii.
    from skchain.metrics import make_chain_scorer

    exact = make_chain_scorer(person.chains, "f1")
    folds = KFold(2, shuffle=True, random_state=0)
    for n_neighbors in (6, 10):
        for train, _ in folds.split(person.X):
            by_meta = clone(meta).set_params(segmenter__n_neighbors=n_neighbors).fit(person.X[train])
            by_pipe = (
                _paper_pipeline()
                .set_params(reject__segments="column", segment__n_neighbors=n_neighbors)
                .fit(person.X[train], person.labels[train])
            )
            np.testing.assert_array_equal(by_pipe[-1].labels_, by_meta.labels_)
            assert _chain_summary(by_pipe[-1]) == _chain_summary(by_meta)
    for search in (
        GridSearchCV(meta, {"segmenter__n_neighbors": [6, 10]}, scoring=exact, cv=folds),
        GridSearchCV(
            _paper_pipeline().set_params(reject__segments="column"),
            {"segment__n_neighbors": [6, 10]},
            scoring=exact,
            cv=folds,
        ),
    ):
        scores = search.fit(person.X, person.labels).cv_results_["mean_test_score"]
        assert np.all((scores >= 0) & (scores <= 1))


def test_preprocessing_steps_compose(person):
    # Rotating and scaling every image (an orthogonal map of the trajectory
    # space, times 3) changes nothing downstream.
    c, s = np.cos(0.3), np.sin(0.3)
    rotation = 3.0 * np.array([[c, -s], [s, c]])
    moved = FunctionTransformer(lambda X: (X.reshape(len(X), -1, 2) @ rotation.T).reshape(len(X), -1))
    pipe = Pipeline([("move", moved), *_paper_pipeline().steps]).fit(person.X)
    plain = _paper_pipeline().fit(person.X)
    np.testing.assert_array_equal(pipe[-1].labels_, plain[-1].labels_)
    assert _chain_summary(pipe[-1]) == _chain_summary(plain[-1])
    # A filler for missing entries in front: the pipeline runs on gappy data.
    gappy = person.X.copy()
    gappy[::17, 10:12] = np.nan
    filled = Pipeline(
        [("fill", SimpleImputer()), ("chain", KinematicChainEstimator(10, random_state=0))]
    ).fit(gappy)
    assert filled[-1].labels_.shape == (person.X.shape[0],)
    assert filled[-1].chains_[0].number_of_edges() == 9


def test_precomputed_passes_outliers_and_reads_the_column_in_predict(person):
    labels = person.labels.copy()
    labels[:3] = -1
    X = np.column_stack([person.X, labels])
    model = KinematicChainEstimator(segmenter="precomputed").fit(X)
    assert model.outlier_rejector_ is None and model.segmenter_ is None
    np.testing.assert_array_equal(model.labels_, labels)
    np.testing.assert_array_equal(model.predict(X), labels)
    unknown = X.copy()
    unknown[:5, -1] = 99
    assert np.all(model.predict(unknown)[:5] == -1)


@pytest.mark.parametrize(
    "X, match",
    [
        (np.ones((20, 8)), "even number"),  # no column: 7 trajectory columns
        (np.column_stack([np.ones((20, 8)), np.full(20, 0.5)]), "integer segment labels"),
        (np.column_stack([np.ones((20, 8)), np.full(20, -2)]), ">= 0, or -1"),
    ],
)
def test_precomputed_bad_column(X, match):
    with pytest.raises(ValueError, match=match):
        KinematicChainEstimator(segmenter="precomputed").fit(X)


def test_clone_keeps_the_pipeline_spelling(person):
    pipe = clone(_paper_pipeline())
    assert pipe.get_params()["chain__segmenter"] == "precomputed"
    assert pipe.get_params()["reject__segments"] == "auto"


def test_the_articulated_segmenter_is_a_pipeline_step_equal_to_the_default(person):
    segment = ArticulatedMotionClustering(n_clusters=10, random_state=0)
    pipe = Pipeline(
        [
            ("segment", segment),
            ("reject", SubspaceRANSAC(random_state=0)),
            ("chain", KinematicChainEstimator(segmenter="precomputed")),
        ]
    ).fit(person.X)
    default = KinematicChainEstimator(n_clusters=10, random_state=0).fit(person.X)
    np.testing.assert_array_equal(pipe[-1].labels_, default.labels_)
    assert _chain_summary(pipe[-1]) == _chain_summary(default)
    # fit_transform appends the training labels, transform the nearest subspace's.
    fitted = clone(segment)
    column = fitted.fit_transform(person.X)[:, -1]
    np.testing.assert_array_equal(column, fitted.labels_)
    np.testing.assert_array_equal(fitted.transform(person.X)[:, -1], fitted.predict(person.X))
    assert fitted.get_feature_names_out()[-1] == "segment"
