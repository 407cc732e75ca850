"""KinematicChainEstimator end to end on synthetic articulated scenes."""

import pickle

import networkx as nx
import numpy as np
import pytest
from sklearn.base import BaseEstimator

from skchain import KinematicChainEstimator, LocalSubspaceClustering, SubspaceRANSAC
from skchain.datasets import make_articulated
from skchain.metrics import match_labels, segmentation_error
from skchain.subspace import subspace_basis
from skchain.utils._testing import GivenLabels


def _edges(model, scene):
    """Estimated chain edges in the scene's part labels, with their types."""
    inliers = scene.labels >= 0
    to_true = match_labels(scene.labels[inliers], model.labels_[inliers])
    return {
        frozenset((to_true[a], to_true[b])): t
        for chain in model.chains_
        for a, b, t in chain.edges(data="type")
    }


def _true_edges(scene):
    return {frozenset(e[:2]): e[2] for c in scene.chains for e in c.edges(data="type")}


@pytest.mark.parametrize("seed", range(3))
def test_noise_free_human_exact_chain_and_link_types(seed):
    scene = make_articulated("human", random_state=seed)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    assert segmentation_error(scene.labels, model.labels_) == 0.0
    assert len(model.chains_) == 1 and nx.is_tree(model.chains_[0])
    assert _edges(model, scene) == _true_edges(scene)


def _edge_set(edges):
    return set(edges)


@pytest.mark.parametrize("seed", range(3))
def test_noise_free_arm_exact_chain_and_link_types(seed):
    scene = make_articulated("arm", random_state=seed)
    model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    assert _edges(model, scene) == _true_edges(scene)


def test_link_types_at_1px():
    # Seed 0 at 1 px: the second principal angle's sharing cost (the earlier
    # rule) typed a joint of this scene as an axis; the spectral test types
    # all nine links right (18 of 20 scenes in benchmarks/chains.py).
    scene = make_articulated("human", noise=1.0, random_state=0)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    assert _edges(model, scene) == _true_edges(scene)


def test_axis_statistic_is_noise_for_an_axis_and_signal_for_a_joint():
    from skchain.chain import axis_statistic

    rng = np.random.default_rng(0)
    shared = rng.normal(size=(2, 120))

    def part(directions):
        rows = rng.normal(size=(20, 4)) @ np.vstack([directions, rng.normal(size=(2, 120))])
        return rows + 0.05 * rng.normal(size=rows.shape)

    def statistic(a, b):
        return axis_statistic(a, b, subspace_basis(a, 4), subspace_basis(b, 4))

    a, axis_partner = part(shared), part(shared)
    joint_partner = part(np.vstack([shared[:1], rng.normal(size=(1, 120))]))
    assert 0.9 < statistic(a, axis_partner) < 1.05 < 10 < statistic(a, joint_partner)
    # A ratio of singular values: the scene's scale does not enter.
    assert statistic(1e3 * a, 1e3 * axis_partner) == pytest.approx(statistic(a, axis_partner))
    # Too few rows for a seventh direction: nothing to test.
    bases = subspace_basis(a, 4), subspace_basis(axis_partner, 4)
    assert axis_statistic(a[:3], axis_partner[:3], *bases) == np.inf
    with pytest.raises(ValueError, match="same frames"):
        axis_statistic(a, axis_partner[:, :100], *bases)
    with pytest.raises(ValueError, match="weights must mark the stacked rows"):
        axis_statistic(a, axis_partner, *bases, np.ones((5, 120)))


def test_low_noise_arm_chain():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    assert _edge_set(_edges(model, scene)) == _edge_set(_true_edges(scene))


def test_fitted_attributes_and_tables():
    scene = make_articulated("human", random_state=4)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    S = model.segments_.size
    assert model.proximity_.shape == model.second_proximity_.shape == (S, S)
    np.testing.assert_allclose(model.proximity_, model.proximity_.T)
    assert np.all(model.second_proximity_ >= model.proximity_ - 1e-12)
    assert model.graph_.number_of_edges() == S * (S - 1) // 2
    for node, data in model.chains_[0].nodes(data=True):
        assert data["n_trajectories"] == 20 and data["dim"] == 4
    for a, b, edge in model.chains_[0].edges(data=True):
        assert edge["angle"] < 1e-6 and edge["position"].shape == (60, 2)
        assert set(edge) >= {"angle", "second_angle", "type", "axis_statistic", "position"}
        assert ("axis_points" in edge) == (edge["type"] == "axis")
    assert model.predict(scene.X).shape == (200,)
    np.testing.assert_array_equal(model.predict(scene.X), model.labels_)


def test_joint_positions_on_the_noise_free_human():
    scene = make_articulated("human", random_state=5)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    to_est = {v: k for k, v in match_labels(scene.labels, model.labels_).items()}
    errors = []
    for (a, b), joint in scene.joints.items():
        edge = model.chains_[0].edges[to_est[a], to_est[b]]
        if edge["type"] == "joint":
            err = np.linalg.norm(edge["position"] - joint, axis=1)
        else:
            # Distance of the true hinge point to the estimated axis line.
            p, q = edge["axis_points"]
            d = (q - p) / np.linalg.norm(q - p, axis=1, keepdims=True)
            r = joint - p
            err = np.abs(r[:, 0] * d[:, 1] - r[:, 1] * d[:, 0])
        errors.append(np.median(err))
    assert np.median(errors) / scene.extent < 0.02
    assert np.max(errors) / scene.extent < 0.01  # noise-free: essentially exact


def test_two_objects_two_chains():
    scene = make_articulated("arm", n_objects=2, noise=0.3, random_state=1)
    labels = scene.labels
    for threshold in ("auto", 0.1):
        model = KinematicChainEstimator(
            segmenter=GivenLabels(labels), threshold=threshold, random_state=0
        ).fit(scene.X)
        assert len(model.chains_) == 2
        assert _edge_set(_edges(model, scene)) == _edge_set(_true_edges(scene))


def test_tiny_threshold_leaves_single_parts():
    scene = make_articulated("arm", noise=0.3, random_state=2)
    model = KinematicChainEstimator(segmenter=GivenLabels(scene.labels), threshold=1e-9).fit(scene.X)
    assert len(model.chains_) == 5
    assert all(c.number_of_nodes() == 1 for c in model.chains_)


def test_outliers_marked_not_dropped():
    scene = make_articulated("arm", noise=0.3, outlier_fraction=0.1, random_state=3)
    y = np.where(scene.labels < 0, 0, scene.labels)
    model = KinematicChainEstimator(segmenter=GivenLabels(y), random_state=0).fit(scene.X)
    assert model.labels_.shape == scene.labels.shape
    assert np.mean(model.labels_[scene.labels < 0] == -1) >= 0.9
    assert _edge_set(_edges(model, scene)) == _edge_set(_true_edges(scene))


def test_passthrough_and_custom_steps():
    scene = make_articulated("arm", noise=0.3, random_state=4)
    model = KinematicChainEstimator(
        segmenter=LocalSubspaceClustering(5, rank="noise", random_state=0),
        outlier_rejector="passthrough",
    ).fit(scene.X)
    assert model.outlier_rejector_ is None and np.all(model.labels_ >= 0)
    assert _edges(model, scene) == _true_edges(scene)
    model = KinematicChainEstimator(
        n_clusters=5, outlier_rejector=SubspaceRANSAC(subspace_dim=4, random_state=1), random_state=0
    ).fit(scene.X)
    assert _edges(model, scene) == _true_edges(scene)


def test_non_rigid_head_links_to_the_body():
    scene = make_articulated("human", non_rigid=["head"], noise=0.2, random_state=6)
    model = KinematicChainEstimator(segmenter=GivenLabels(scene.labels)).fit(scene.X)
    head, body = scene.part_names.index("head"), scene.part_names.index("body")
    assert model.graph_.nodes[head]["dim"] == 7
    assert model.chains_[0].has_edge(head, body)
    assert _edges(model, scene) == _true_edges(scene)


def test_small_parts_become_outliers_with_a_warning():
    scene = make_articulated("arm", random_state=7)
    y = scene.labels.copy()
    y[:3] = 7  # a 3-trajectory part cannot hold a 4-dimensional subspace
    with pytest.warns(UserWarning, match=r"Part\(s\) \[7\]"):
        model = KinematicChainEstimator(segmenter=GivenLabels(y), outlier_rejector="passthrough").fit(scene.X)
    assert np.all(model.labels_[:3] == -1) and 7 not in model.segments_


def test_pickle_round_trip():
    scene = make_articulated("arm", random_state=8)
    model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    again = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(again.predict(scene.X), model.predict(scene.X))
    assert set(again.chains_[0].edges) == set(model.chains_[0].edges)
    for a, b, edge in model.chains_[0].edges(data=True):
        np.testing.assert_array_equal(again.chains_[0].edges[a, b]["position"], edge["position"])


@pytest.mark.parametrize(
    "X, params, match",
    [
        (np.ones((20, 7)), {"n_clusters": 2}, "even number"),
        (np.ones((20, 8)), {"n_clusters": 0}, "n_clusters"),
        (np.full((20, 8), np.nan), {"n_clusters": 2}, "observed \\(not NaN\\) in more than"),
        (np.full((20, 8), np.inf), {"n_clusters": 2}, "infinity"),
        (np.ones((20, 8)), {"n_clusters": 2, "threshold": -0.1}, "threshold"),
        (np.ones((20, 8)), {"n_clusters": 2, "axis_cutoff": 0}, "axis_cutoff"),
        (np.ones((20, 8)), {"n_clusters": 2, "outlier_rejector": "drop"}, "outlier_rejector"),
    ],
)
def test_bad_input(X, params, match):
    with pytest.raises(ValueError, match=match):
        KinematicChainEstimator(**params).fit(X)


@pytest.mark.parametrize("seed", range(3))
def test_person_at_one_pixel_of_noise(seed):
    # Pinned from benchmarks/chains.py (exact chain in 20 of 20 seeds at 1 px).
    scene = make_articulated("human", noise=1.0, random_state=seed)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    kept = model.labels_ >= 0
    assert segmentation_error(scene.labels[kept], model.labels_[kept]) <= 0.02
    assert _edge_set(_edges(model, scene)) == _edge_set(_true_edges(scene))


def test_person_with_ten_percent_outliers():
    scene = make_articulated("human", noise=0.5, outlier_fraction=0.1, random_state=0)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    assert np.mean(model.labels_[scene.labels < 0] == -1) >= 0.9
    assert _edge_set(_edges(model, scene)) == _edge_set(_true_edges(scene))


class LabelsOnlyRejector(BaseEstimator):
    """An outlier rejector with only fit(X, labels) and labels_."""

    def fit(self, X, y):
        self.labels_ = np.asarray(y)
        return self


def test_a_minimal_outlier_rejector_is_enough():
    scene = make_articulated("arm", random_state=9)
    model = KinematicChainEstimator(
        segmenter=GivenLabels(scene.labels), outlier_rejector=LabelsOnlyRejector()
    ).fit(scene.X)
    assert _edges(model, scene) == _true_edges(scene)


def test_hull_gap_needs_the_same_frames():
    from skchain.chain import hull_gap

    with pytest.raises(ValueError, match="over the same frames"):
        hull_gap(np.ones((6, 8)), np.ones((6, 10)))


def test_member_radii_hold_every_member_and_mark_far_tracks():
    scene = make_articulated("human", noise=1.0, random_state=0)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    centered = scene.X - np.tile(model.image_origin_, scene.X.shape[1] // 2)
    for k, segment in enumerate(model.segments_):
        rows = centered[model.labels_ == segment]
        basis = model.subspaces_[k]
        distances = np.linalg.norm(rows - (rows @ basis) @ basis.T, axis=1)
        assert distances.max() <= model.member_radii_[k]
    far = scene.X[:1] + np.random.default_rng(0).normal(scale=50.0, size=(1, scene.X.shape[1]))
    assert model.predict(far)[0] == -1


def test_fit_best_shows_only_the_winners_warnings():
    import warnings

    from skchain.chain._candidates import fit_best

    def fit_one(option):
        warnings.warn(f"fit {option}", UserWarning)
        return option

    with pytest.warns(UserWarning) as caught:
        option, fit = fit_best(fit_one, [3, 1, 2], cost=lambda fit: fit)
    assert (option, fit) == (1, 1)
    assert [str(w.message) for w in caught] == ["fit 1"]


def test_refill_is_complete_by_parts_with_a_given_dimension():
    from skchain.chain._gaps import refill
    from skchain.missing import complete_by_parts, read_gaps

    scene = make_articulated("arm", noise=1.0, missing_fraction=0.3, random_state=0)
    gaps = read_gaps(scene.X)
    refilled, dims_of = refill(scene.X, gaps, scene.labels, gaps.filled, 4)
    assert dims_of == dict.fromkeys(range(5), 4)
    expected = complete_by_parts(scene.X, gaps.observed, scene.labels, gaps.filled, dims_of)
    np.testing.assert_array_equal(refilled, expected)


def test_gappy_link_statistics_do_not_depend_on_the_label_numbers():
    # With gaps the axis test draws its noise reference row by row; the
    # same parts under other label numbers must give every link the same
    # statistic.
    scene = make_articulated("arm", noise=1.0, missing_fraction=0.3, random_state=2)
    renumber = np.array([3, 0, 4, 1, 2])
    statistics = []
    for labels in (scene.labels, renumber[scene.labels]):
        model = KinematicChainEstimator(segmenter="precomputed").fit(np.column_stack([scene.X, labels]))
        back = {int(label): int(np.flatnonzero(renumber == label)[0]) for label in model.segments_}
        if labels is scene.labels:
            back = {int(label): int(label) for label in model.segments_}
        statistics.append(
            {
                frozenset((back[a], back[b])): edge["axis_statistic"]
                for chain in model.chains_
                for a, b, edge in chain.edges(data=True)
            }
        )
    assert statistics[0].keys() == statistics[1].keys() and len(statistics[0]) == 4
    for link, value in statistics[0].items():
        assert statistics[1][link] == pytest.approx(value, rel=1e-9)
