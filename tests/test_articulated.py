"""make_articulated: the geometry the chain estimator relies on."""

import networkx as nx
import numpy as np
import pytest

from skchain.datasets import make_articulated
from skchain.subspace import principal_angles, subspace_basis


def _rank(rows, rtol=1e-9):
    s = np.linalg.svd(rows, compute_uv=False)
    return int(np.count_nonzero(s > rtol * s[0]))


@pytest.mark.parametrize("preset, n_parts, n_links", [("human", 10, 9), ("arm", 5, 4)])
def test_presets_are_trees_of_rank_four_parts(preset, n_parts, n_links):
    scene = make_articulated(preset, random_state=0)
    assert scene.X.shape == (20 * n_parts, 120)
    assert len(scene.chains) == 1 and nx.is_tree(scene.chains[0])
    assert scene.chains[0].number_of_edges() == n_links
    for k in range(n_parts):
        assert _rank(scene.X[scene.labels == k]) == 4


def test_links_intersect_in_one_dimension_for_joints_two_for_axes():
    scene = make_articulated("human", random_state=1)
    X, labels = scene.X, scene.labels
    for a, b, link in scene.chains[0].edges(data="type"):
        Qa, Qb = subspace_basis(X[labels == a], 4), subspace_basis(X[labels == b], 4)
        shared = int(np.count_nonzero(principal_angles(Qa, Qb) < 1e-6))
        assert shared == (1 if link == "joint" else 2), (scene.part_names[a], scene.part_names[b])
    # Rank of the whole scene: 4 per part minus what the links share.
    assert _rank(X) == 40 - 5 - 2 * 4
    types = sorted(t for *_, t in scene.chains[0].edges(data="type"))
    assert types.count("axis") == 4 and types.count("joint") == 5


def test_joint_trajectories_are_affine_combinations_of_both_parts():
    scene = make_articulated("human", random_state=2)
    for (a, b), joint in scene.joints.items():
        for part in (a, b):
            rows = scene.X[scene.labels == part]
            # Solve joint = sum_i w_i rows_i with sum w = 1 (exactly, noise-free).
            A = np.vstack([rows.T, np.ones(rows.shape[0])])
            target = np.append(joint.ravel(), 1.0)
            w, *_ = np.linalg.lstsq(A, target, rcond=None)
            np.testing.assert_allclose(A @ w, target, atol=1e-6)


def test_non_rigid_parts_span_three_k_plus_one():
    scene = make_articulated("human", non_rigid=["head"], n_key_shapes=2, random_state=3)
    head = scene.part_names.index("head")
    assert _rank(scene.X[scene.labels == head]) == 7


def test_outliers_noise_and_objects():
    scene = make_articulated("arm", n_objects=2, outlier_fraction=0.1, random_state=4)
    assert len(scene.chains) == 2
    assert np.count_nonzero(scene.labels == -1) == 20
    assert set(scene.labels[scene.labels >= 0]) == set(range(10))
    clean = make_articulated("arm", random_state=5)
    noisy = make_articulated("arm", noise=0.01, noise_units="extent", random_state=5)
    assert np.std(noisy.X - clean.X) == pytest.approx(6.4, rel=0.1)
    np.testing.assert_array_equal(clean.X, make_articulated("arm", random_state=5).X)


def test_perspective_camera_breaks_the_affine_model_only_a_little():
    affine = make_articulated("arm", random_state=6)
    persp = make_articulated("arm", camera="perspective", random_state=6)
    rows = persp.X[persp.labels == 1]
    s = np.linalg.svd(rows, compute_uv=False)
    assert 1e-9 * s[0] < s[4] < 0.05 * s[0]
    assert not np.allclose(affine.X, persp.X)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"preset": "dog"}, "preset"),
        ({"n_points": 1}, "n_points"),
        ({"noise": -1.0}, "noise"),
        ({"noise_units": "cm"}, "noise_units"),
        ({"outlier_fraction": 1.5}, "outlier_fraction"),
        ({"camera": "fisheye"}, "camera"),
        ({"non_rigid": ["tail"]}, "unknown parts"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_articulated(**kwargs)
