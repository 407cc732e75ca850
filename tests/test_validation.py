"""Bad input gets a clear ValueError; degenerate but legal input a UserWarning and a result."""

import warnings

import numpy as np
import pytest

from skchain import KinematicChainEstimator, LocalSubspaceClustering, SubspaceRANSAC
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated
from skchain.metrics import match_labels, segmentation_error
from skchain.utils._testing import GivenLabels


@pytest.fixture(scope="module")
def arm():
    return make_articulated("arm", noise=0.5, random_state=0)


def _with(X, index, value):
    X = X.copy()
    X[index] = value
    return X


ESTIMATORS = {
    "segmentation": lambda: LocalSubspaceClustering(5, random_state=0),
    "articulated": lambda: ArticulatedMotionClustering(5, random_state=0),
    "chain": lambda: KinematicChainEstimator(5, random_state=0),
}

BAD_INPUT = {
    "NaN": (lambda X: _with(X, (3, 7), np.nan), "NaN"),
    "inf": (lambda X: _with(X, (3, 7), np.inf), "infinity"),
    "an all-NaN row": (lambda X: _with(X, 5, np.nan), "NaN"),
    "no rows": (lambda X: X[:0], "0 sample"),
    "no columns": (lambda X: X[:, :0], "0 feature"),
    "fewer trajectories than parts": (lambda X: X[:3], "n_clusters=5 exceeds the number of samples"),
}


@pytest.mark.parametrize("estimator", ESTIMATORS)
@pytest.mark.parametrize("case", BAD_INPUT)
def test_bad_input_is_a_value_error_naming_the_problem(arm, estimator, case):
    if case == "an all-NaN row":
        pytest.skip(
            "legal for trajectories: an unobserved track becomes an outlier "
            "(tests/test_missing.py::test_all_nan_row_is_an_outlier)"
        )
    make_input, match = BAD_INPUT[case]
    with pytest.raises(ValueError, match=match):
        ESTIMATORS[estimator]().fit(make_input(arm.X))


@pytest.mark.parametrize("estimator", ["articulated", "chain"])
def test_trajectory_estimators_reject_odd_columns(arm, estimator):
    with pytest.raises(ValueError, match="an x and a y per frame"):
        ESTIMATORS[estimator]().fit(arm.X[:, :-1])


def test_too_few_trajectories_for_the_subspaces(arm):
    # 24 trajectories cannot give 5 parts 6 each (4 dimensions, checked).
    with pytest.raises(ValueError, match="each part needs at least 6"):
        ArticulatedMotionClustering(5, outlier_threshold=None).fit(arm.X[::4][:24])


def test_negative_and_wrong_typed_parameters(arm):
    with pytest.raises(ValueError, match="threshold"):
        KinematicChainEstimator(5, threshold=-0.1).fit(arm.X)
    with pytest.raises(ValueError, match="n_clusters"):
        LocalSubspaceClustering(n_clusters="three").fit(arm.X)
    with pytest.raises(ValueError, match="residual_threshold"):
        SubspaceRANSAC(residual_threshold=-1).fit(arm.X, arm.labels)


def _fit_warns(estimator, X, match):
    with pytest.warns(UserWarning, match=match):
        return estimator.fit(X)


def test_a_single_frame_warns_and_still_segments(arm):
    model = _fit_warns(ArticulatedMotionClustering(5, random_state=0), arm.X[:, :2], "single frame")
    assert model.labels_.shape == (arm.X.shape[0],)


def test_trajectories_that_never_move_warn(arm):
    X = arm.X.copy()
    X[:20] = np.tile(X[:20, :2], X.shape[1] // 2)
    model = _fit_warns(KinematicChainEstimator(5, random_state=0), X, "20 of 100 trajectories never move")
    assert len(model.chains_) >= 1


def test_identical_still_tracks_warn_once_each_and_nothing_divides_by_zero():
    # Every track the same still point: no motion, no noise, nothing to divide by.
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = KinematicChainEstimator(random_state=0).fit(np.ones((20, 8)))
    messages = [str(w.message) for w in caught]
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)], messages
    assert sum("never move" in m for m in messages) == 1
    assert sum("duplicate trajectories" in m for m in messages) == 1
    link = next(iter(model.chains_[0].edges.values()))
    assert np.isfinite(link["position"]).all() and link["angle"] == 0.0


def test_still_tracks_with_gaps_warn_once_though_both_segmentations_see_them():
    import warnings

    from skchain.datasets import make_articulated

    X = make_articulated("arm", noise=0.5, missing_fraction=0.2, random_state=0).X
    X[:10] = np.tile(np.nanmean(X[:10].reshape(10, -1, 2), axis=1), X.shape[1] // 2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        KinematicChainEstimator(5, random_state=0).fit(X)
    assert sum("10 of 100 trajectories never move" in str(w.message) for w in caught) == 1


def test_duplicate_trajectories_warn(arm):
    X = np.vstack([arm.X, arm.X[:10]])
    model = _fit_warns(ArticulatedMotionClustering(5, random_state=0), X, "10 duplicate trajectories")
    assert model.labels_.shape == (110,)


def test_a_part_that_barely_moves_warns(arm):
    X = arm.X.copy()
    points = X[80:100].reshape(20, -1, 2)
    still = points.mean(axis=1, keepdims=True) + 0.3 * np.random.default_rng(0).normal(size=points.shape)
    X[80:100] = still.reshape(20, -1)
    model = _fit_warns(
        KinematicChainEstimator(segmenter=GivenLabels(arm.labels)), X, r"Part\(s\) \[4\] barely move"
    )
    assert model.segments_.size == 5


def test_two_parts_with_the_same_motion_warn(arm):
    # The base split in two: two "parts" that move as one rigid body.
    labels = arm.labels.copy()
    labels[10:20] = 5
    model = _fit_warns(
        KinematicChainEstimator(segmenter=GivenLabels(labels)), arm.X, r"Linked parts \[\(0, 5\)\] move alike"
    )
    assert model.chains_[0].has_edge(0, 5)


def test_a_clean_scene_gives_no_warning(arm):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        KinematicChainEstimator(5, random_state=0).fit(arm.X)


@pytest.mark.parametrize("scale", [1e-8, 1e8])
def test_enormous_and_tiny_coordinates_give_the_same_result(arm, scale):
    reference = KinematicChainEstimator(5, random_state=0).fit(arm.X)
    scaled = KinematicChainEstimator(5, random_state=0).fit(arm.X * scale)
    _assert_same_result(scaled, reference)


def _assert_same_result(model, reference, exact=True):
    """The same partition and the same chains (typed, if exact), up to numbering.

    Rounding to integers adds about 0.3 px of noise, which may move a few
    tracks and retype a link.
    """
    error = segmentation_error(reference.labels_, model.labels_)
    assert error == 0 if exact else error <= 0.05
    to_reference = match_labels(reference.labels_, model.labels_)
    edges = sorted(
        (*sorted((to_reference[a], to_reference[b])), t if exact else None)
        for chain in model.chains_
        for a, b, t in chain.edges(data="type")
    )
    assert edges == sorted(
        (*sorted((a, b)), t if exact else None)
        for chain in reference.chains_
        for a, b, t in chain.edges(data="type")
    )


@pytest.mark.parametrize(
    "convert", [lambda X: X.astype(np.float32), lambda X: X.tolist(), lambda X: np.round(X).astype(int)]
)
def test_float32_lists_and_integers_are_accepted(arm, convert):
    reference = KinematicChainEstimator(5, random_state=0).fit(arm.X)
    model = KinematicChainEstimator(5, random_state=0).fit(convert(arm.X))
    _assert_same_result(model, reference, exact=False)


@pytest.mark.parametrize("estimator", ["segmentation", "articulated", "chain"])
def test_a_3d_array_of_points_says_how_to_reshape(arm, estimator):
    points = arm.X.reshape(len(arm.X), -1, 2)  # (n_tracks, n_frames, 2)
    with pytest.raises(
        ValueError, match=r"shape \(100, 60, 2\).*pass X\.reshape\(len\(X\), -1\) \(shape \(100, 120\)\)"
    ):
        ESTIMATORS[estimator]().fit(points)
    # The reshape it names gives back the trajectories, and fits.
    np.testing.assert_array_equal(points.reshape(len(points), -1), arm.X)
    with pytest.raises(ValueError, match=r"X\.transpose\(0, 2, 1\)\.reshape\(len\(X\), -1\)"):
        ESTIMATORS[estimator]().fit(points.transpose(0, 2, 1).tolist())


def test_ransac_says_how_to_reshape_a_3d_array_of_points(arm):
    points = arm.X.reshape(len(arm.X), -1, 2)
    with pytest.raises(ValueError, match=r"pass X\.reshape\(len\(X\), -1\)"):
        SubspaceRANSAC(random_state=0).fit(points, arm.labels)
