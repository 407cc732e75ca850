"""The whole-part search after k-subspaces: re-split pairs, merge one pair and split another."""

import numpy as np
import pytest

from skchain.cluster import ArticulatedMotionClustering
from skchain.cluster._articulated._k_subspaces import total_residual
from skchain.cluster._articulated._neighbors import image_order, mean_image_distances
from skchain.cluster._articulated._search import (
    adjacent_pairs,
    merge_and_split,
    resplit_pairs,
    search_parts,
    two_subspaces,
)
from skchain.datasets import make_articulated
from skchain.metrics import segmentation_error

DIM = 4


def _scene(random_state=0):
    scene = make_articulated("human", noise=1.0, random_state=random_state)
    X = scene.X
    neighbors = image_order(mean_image_distances(X))[:, 1:11]
    positions = X.reshape(len(X), -1, 2).mean(axis=1)
    return scene, X, neighbors, positions


def _adjacent_true_parts(scene, neighbors):
    k = int(scene.labels.max() + 1)
    return adjacent_pairs(scene.labels, neighbors, k), k


def test_two_subspaces_runs_every_start_and_marks_starts_that_starve_a_side():
    rng = np.random.default_rng(0)
    # Two 2-D subspaces of a 6-D space, 20 rows each.
    bases = [np.linalg.qr(rng.normal(size=(6, 2)))[0] for _ in range(2)]
    coords = np.vstack([rng.normal(size=(20, 2)) @ basis.T for basis in bases])
    truth = np.arange(40) >= 20
    starts = np.array([truth, ~truth, np.arange(40) >= 37])
    sides, costs = two_subspaces(coords, starts, 2)
    assert sides.shape == (3, 40) and costs.shape == (3,)
    assert costs[0] == pytest.approx(0.0, abs=1e-9) and np.array_equal(sides[0], truth)
    assert np.array_equal(sides[1], ~truth)
    # A side of dim + 1 rows or fewer fits exactly, so it cannot count.
    starts = np.array([np.arange(40) >= 37, np.arange(40) >= 36])
    _, costs = two_subspaces(coords, starts, 2, n_iter=0)
    assert np.isinf(costs[0]) and np.isfinite(costs[1])


def test_a_misplaced_boundary_between_linked_parts_is_moved_back():
    scene, X, neighbors, positions = _scene()
    pairs, k = _adjacent_true_parts(scene, neighbors)
    a, b = pairs[0]
    labels = scene.labels.copy()
    # Hand the half of part a nearest to part b over to b.
    in_a = np.flatnonzero(labels == a)
    toward_b = (positions[in_a] - positions[labels == a].mean(axis=0)) @ (
        positions[labels == b].mean(axis=0) - positions[labels == a].mean(axis=0)
    )
    labels[in_a[toward_b > np.median(toward_b)]] = b
    assert segmentation_error(scene.labels, labels) > 0.02
    moved = resplit_pairs(X, labels, k, DIM, neighbors, positions)
    assert segmentation_error(scene.labels, moved) == 0.0
    assert total_residual(X, moved, k, DIM) < total_residual(X, labels, k, DIM)


def test_a_merged_pair_and_a_split_part_are_undone_in_one_move():
    scene, X, neighbors, positions = _scene()
    pairs, k = _adjacent_true_parts(scene, neighbors)
    a, b = pairs[0]
    other = next(part for part in range(k) if part not in (a, b))
    labels = scene.labels.copy()
    labels[labels == b] = a  # two linked parts merged ...
    members = np.flatnonzero(scene.labels == other)
    labels[members[positions[members, 1] > np.median(positions[members, 1])]] = b  # ... one split
    assert segmentation_error(scene.labels, labels) > 0.05
    moved = merge_and_split(X, labels, k, DIM, neighbors, positions, np.random.RandomState(0))
    assert segmentation_error(scene.labels, moved) == 0.0


def test_the_search_never_raises_the_total_residual_and_keeps_a_fixed_point():
    scene, X, neighbors, positions = _scene(random_state=1)
    k = int(scene.labels.max() + 1)
    rng = np.random.default_rng(1)
    for _ in range(3):
        labels = scene.labels.copy()
        flip = rng.random(len(labels)) < 0.15
        labels[flip] = rng.integers(k, size=flip.sum())
        moved = search_parts(X, labels, k, DIM, neighbors, positions, random_state=np.random.RandomState(0))
        assert total_residual(X, moved, k, DIM) <= total_residual(X, labels, k, DIM)
    # The truth is a fixed point: no move lowers its residual.
    kept = search_parts(X, scene.labels, k, DIM, neighbors, positions, random_state=np.random.RandomState(0))
    assert np.array_equal(kept, scene.labels)


def test_part_moves_mend_a_humanoid_whose_ensemble_cuts_parts_wrongly():
    # 13 parts, 11-34 tracks each, 0.5% noise: the ensemble alone leaves
    # torso, waist and limbs cut in wrong places (9.7% here).
    scene = make_articulated(
        "humanoid",
        n_frames=200,
        n_points=(11, 34),
        amplitude=1.0,
        noise=0.005,
        noise_units="extent",
        random_state=100,
    )
    k = int(scene.labels.max() + 1)
    without = ArticulatedMotionClustering(k, random_state=0).fit(scene.X)
    with_moves = ArticulatedMotionClustering(k, part_moves=True, random_state=0).fit(scene.X)
    assert segmentation_error(scene.labels, without.labels_) > 0.08
    assert segmentation_error(scene.labels, with_moves.labels_) < 0.05
    assert with_moves.residual_ < without.residual_


def test_the_benchmark_script_measures_both_segmenters(capsys):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "part_moves.py"
    spec = importlib.util.spec_from_file_location("part_moves_benchmark", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(["--presets", "serial", "--seeds", "1"])
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("seeds 100-100")
    assert [line.split()[1] for line in lines[1:]] == ["part_moves=False", "part_moves=True"]
    assert all("exact" in line and "residual" in line for line in lines[1:])
