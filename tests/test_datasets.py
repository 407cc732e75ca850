import numpy as np
import pytest

from skchain.datasets import make_rigid_motions
from skchain.subspace import estimate_rank


def test_rigid_motions_are_rank_four_each_and_independent():
    X, labels = make_rigid_motions(n_motions=3, n_points=30, n_frames=20, noise=0.0, random_state=0)
    assert X.shape == (90, 40)
    for k in range(3):
        s = np.linalg.svd(X[labels == k], compute_uv=False)
        assert s[4] < 1e-9 * s[0] and s[3] > 1e-3 * s[0]
    s = np.linalg.svd(X, compute_uv=False)
    assert s[11] > 1e-4 * s[0] and s[12] < 1e-9 * s[0]
    assert estimate_rank(X + 1e-3 * np.random.default_rng(0).normal(size=X.shape)) == 12


def test_rigid_motions_deterministic_and_in_the_image():
    a, _ = make_rigid_motions(random_state=3)
    b, _ = make_rigid_motions(random_state=3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, make_rigid_motions(random_state=4)[0])
    assert -100 < a.min() and a.max() < 740


def test_rigid_motions_noise_is_in_pixels():
    clean, _ = make_rigid_motions(noise=0.0, random_state=1)
    noisy, _ = make_rigid_motions(noise=2.0, random_state=1)
    assert np.std(noisy - clean) == pytest.approx(2.0, rel=0.05)


@pytest.mark.parametrize(
    "kwargs, match",
    [({"n_motions": 0}, "n_motions"), ({"n_frames": 2.5}, "n_frames"), ({"noise": -1}, "noise")],
)
def test_rigid_motions_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_rigid_motions(**kwargs)
