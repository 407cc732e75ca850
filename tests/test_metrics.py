import numpy as np
import pytest

from skchain.metrics import match_labels, segmentation_error


def test_segmentation_error_ignores_numbering():
    assert segmentation_error([0, 0, 1, 1, 2], [2, 2, 0, 0, 1]) == 0.0
    assert segmentation_error(["a", "a", "b"], [5, 5, 5]) == pytest.approx(1 / 3)


def test_segmentation_error_with_more_predicted_segments():
    # The extra predicted segment matches nothing: its rows count as wrong.
    assert segmentation_error([0, 0, 1, 1], [0, 0, 1, 2]) == 0.25
    assert match_labels([0, 0, 1, 1], [0, 0, 1, 2]) in ({0: 0, 1: 1}, {0: 0, 2: 1})


def test_segmentation_error_against_brute_force():
    from itertools import permutations

    rng = np.random.default_rng(0)
    for _ in range(20):
        true, pred = rng.integers(0, 3, 30), rng.integers(0, 3, 30)
        best = max(np.mean(np.array(p)[pred] == true) for p in permutations(range(3)))
        assert segmentation_error(true, pred) == pytest.approx(1 - best)


def test_bad_labels():
    with pytest.raises(ValueError, match="same length"):
        segmentation_error([0, 1], [0])
    with pytest.raises(ValueError, match="empty"):
        segmentation_error([], [])
