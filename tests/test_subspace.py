"""Subspace geometry: principal angles, bases, ranks, distances, affinity."""

import numpy as np
import pytest
from scipy.linalg import subspace_angles

from skchain.subspace import (
    AffineHull,
    affine_hull,
    distance_to_subspace,
    distances_to_subspaces,
    estimate_rank,
    gram_basis,
    orthonormalize,
    principal_angles,
    projector_features,
    residuals_to_subspace,
    subspace_affinity,
    subspace_basis,
    too_small_for_subspace,
)


@pytest.mark.parametrize("p, q", [(1, 1), (2, 3), (4, 4), (5, 2), (3, 7)])
def test_principal_angles_match_scipy(p, q):
    rng = np.random.default_rng(p * 10 + q)
    for _ in range(20):
        A, B = rng.normal(size=(12, p)), rng.normal(size=(12, q))
        expected = np.sort(subspace_angles(A, B))
        np.testing.assert_allclose(principal_angles(A, B), expected, atol=1e-12)


def test_principal_angles_of_nearly_identical_subspaces_are_accurate():
    rng = np.random.default_rng(0)
    A = orthonormalize(rng.normal(size=(20, 4)))
    for eps in (1e-4, 1e-8, 1e-11):
        # Rotate A by a tiny known angle in the plane of its first column and
        # a direction orthogonal to A: exactly one principal angle is eps.
        w = rng.normal(size=20)
        w -= A @ (A.T @ w)
        w /= np.linalg.norm(w)
        B = A.copy()
        B[:, 0] = np.cos(eps) * A[:, 0] + np.sin(eps) * w
        angles = principal_angles(A, B)
        np.testing.assert_allclose(angles[-1], eps, rtol=1e-6, atol=1e-15)
        np.testing.assert_allclose(angles[:-1], 0.0, atol=1e-14)


def test_principal_angles_extremes_and_order():
    e = np.eye(4)
    np.testing.assert_allclose(principal_angles(e[:, :2], e[:, 2:]), [np.pi / 2] * 2)
    np.testing.assert_allclose(principal_angles(e[:, :2], e[:, :2] @ [[2, 1], [0, 3]]), [0, 0], atol=1e-15)
    angles = principal_angles(np.random.default_rng(1).normal(size=(9, 3)), e[:, :3].repeat(3, axis=0)[:9])
    assert np.all(np.diff(angles) >= 0)


def test_principal_angles_batched_equal_one_by_one():
    rng = np.random.default_rng(2)
    A, B = rng.normal(size=(7, 10, 3)), rng.normal(size=(7, 10, 2))
    batched = principal_angles(A, B)
    assert batched.shape == (7, 2)
    for k in range(7):
        np.testing.assert_allclose(batched[k], principal_angles(A[k], B[k]))
    # Broadcasting one subspace against a stack.
    np.testing.assert_allclose(principal_angles(A[0], B), principal_angles(A[:1].repeat(7, 0), B))


def test_principal_angles_assume_orthonormal():
    rng = np.random.default_rng(3)
    QA, QB = orthonormalize(rng.normal(size=(8, 3))), orthonormalize(rng.normal(size=(8, 2)))
    np.testing.assert_allclose(principal_angles(QA, QB, assume_orthonormal=True), principal_angles(QA, QB))


@pytest.mark.parametrize(
    "A, B, match",
    [
        (np.ones(3), np.ones((3, 1)), "must be a matrix"),
        (np.ones((3, 1)), np.ones((4, 1)), "same space"),
        (np.full((3, 1), np.nan), np.ones((3, 1)), "NaN or infinity"),
        (np.ones((3, 2)), np.eye(3)[:, :1], "linearly dependent"),
        (np.ones((3, 0)), np.ones((3, 1)), "empty"),
        (np.ones((2, 3)), np.ones((2, 1)), "more columns"),
    ],
)
def test_principal_angles_bad_input(A, B, match):
    with pytest.raises(ValueError, match=match):
        principal_angles(A, B)


def test_subspace_basis_recovers_the_span():
    rng = np.random.default_rng(4)
    true = orthonormalize(rng.normal(size=(15, 3)))
    X = rng.normal(size=(40, 3)) @ true.T
    basis = subspace_basis(X, 3)
    np.testing.assert_allclose(basis.T @ basis, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(principal_angles(basis, true), 0.0, atol=1e-7)
    basis, s = subspace_basis(X + 1e-6 * rng.normal(size=X.shape), return_singular_values=True)
    assert basis.shape == (15, 3) and s.shape == (15,)


@pytest.mark.parametrize(
    "X, dim, match",
    [
        (np.ones((4, 3)), 5, "out of range"),
        (np.ones((4, 3)), "best", "positive int or 'auto'"),
        (np.ones(3), 1, "2-D"),
        (np.empty((0, 3)), 1, "non-empty"),
        (np.array([[1.0, np.inf]]), 1, "NaN or infinity"),
    ],
)
def test_subspace_basis_bad_input(X, dim, match):
    with pytest.raises(ValueError, match=match):
        subspace_basis(X, dim)


@pytest.mark.parametrize("method", ["lsa", "noise"])
@pytest.mark.parametrize("true_rank", [1, 4, 9])
def test_estimate_rank_under_noise(method, true_rank):
    rng = np.random.default_rng(true_rank)
    X = rng.normal(size=(300, true_rank)) @ rng.normal(size=(true_rank, 60))
    X += 1e-3 * rng.normal(size=X.shape)
    assert estimate_rank(X, method=method) == true_rank


def test_estimate_rank_lsa_kappa_trades_size_for_fit():
    rng = np.random.default_rng(5)
    # Singular values 1, 0.1, 0.01: a large penalty keeps only the first.
    X = (
        orthonormalize(rng.normal(size=(50, 3)))
        @ np.diag([1, 0.1, 0.01])
        @ orthonormalize(rng.normal(size=(8, 3))).T
    )
    assert estimate_rank(X, kappa=1e-12) == 3
    assert estimate_rank(X, kappa=0.5) == 1
    assert estimate_rank(X, max_rank=2, kappa=1e-12) == 2


@pytest.mark.parametrize(
    "kwargs, match",
    [({"method": "bic"}, "method must be"), ({"kappa": -1.0}, "non-negative")],
)
def test_estimate_rank_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        estimate_rank(np.eye(3), **kwargs)
    with pytest.raises(ValueError, match="2-D"):
        estimate_rank(np.ones(3))


def test_distances_match_explicit_projection():
    rng = np.random.default_rng(6)
    X = rng.normal(size=(30, 10))
    bases = [orthonormalize(rng.normal(size=(10, d))) for d in (1, 3, 5)]
    D = distances_to_subspaces(X, bases)
    for k, Q in enumerate(bases):
        expected = np.linalg.norm(X - X @ Q @ Q.T, axis=1)
        np.testing.assert_allclose(D[:, k], expected)
        np.testing.assert_allclose(distance_to_subspace(X, Q), expected)
    relative = distances_to_subspaces(X, bases, relative=True)
    np.testing.assert_allclose(relative, D / np.linalg.norm(X, axis=1)[:, None])
    assert np.all(relative <= 1 + 1e-12)


def test_distance_is_accurate_for_vectors_close_to_the_subspace():
    Q = np.eye(3)[:, :2]
    x = np.array([[1e8, 1e8, 1e-3]])
    np.testing.assert_allclose(distance_to_subspace(x, Q), [1e-3], rtol=1e-6)
    np.testing.assert_allclose(distance_to_subspace(np.zeros((1, 3)), Q, relative=True), [0.0])


def test_distances_bad_input():
    with pytest.raises(ValueError, match="expected \\(4, dim\\)"):
        distances_to_subspaces(np.ones((2, 4)), [np.eye(3)])
    with pytest.raises(ValueError, match="2-D"):
        distance_to_subspace(np.ones(4), np.eye(4))


def _affinity_by_loop(bases):
    n = len(bases)
    out = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            out[i, j] = np.exp(-np.sum(np.sin(subspace_angles(bases[i], bases[j])) ** 2))
    return out


def test_subspace_affinity_equals_loop_over_pairs():
    rng = np.random.default_rng(7)
    bases = np.stack([orthonormalize(rng.normal(size=(9, 3))) for _ in range(12)])
    np.testing.assert_allclose(subspace_affinity(bases), _affinity_by_loop(bases), atol=1e-12)


def test_subspace_affinity_with_mixed_dimensions_by_zero_padding():
    rng = np.random.default_rng(8)
    dims = np.array([1, 2, 4, 3])
    padded = np.zeros((4, 8, 4))
    raw = []
    for k, d in enumerate(dims):
        raw.append(orthonormalize(rng.normal(size=(8, d))))
        padded[k, :, :d] = raw[-1]
    np.testing.assert_allclose(subspace_affinity(padded, dims), _affinity_by_loop(raw), atol=1e-12)
    # Against a second set.
    cross = subspace_affinity(padded[:2], dims[:2], other=padded[2:], other_dims=dims[2:])
    np.testing.assert_allclose(cross, _affinity_by_loop(raw)[:2, 2:], atol=1e-12)


def test_projector_features_carry_the_frobenius_product():
    rng = np.random.default_rng(9)
    Q = np.stack([orthonormalize(rng.normal(size=(6, 2))) for _ in range(3)])
    F = projector_features(Q)
    assert F.shape == (3, 21)
    np.testing.assert_allclose(F @ F.T, np.einsum("aij,bik->abjk", Q, Q).__pow__(2).sum((2, 3)))


def test_subspace_affinity_bad_shape():
    with pytest.raises(ValueError, match="n_subspaces, K, d"):
        subspace_affinity(np.eye(3))


def test_residuals_to_subspace_of_a_stack_of_bases_and_accurate_when_tiny():
    rng = np.random.default_rng(11)
    X = rng.normal(size=(15, 8))
    bases = np.linalg.qr(rng.normal(size=(4, 8, 3)))[0]
    stacked = residuals_to_subspace(X, bases)
    assert stacked.shape == (4, 15, 8)
    for k in range(4):
        np.testing.assert_allclose(stacked[k], X - X @ bases[k] @ bases[k].T)
        np.testing.assert_allclose(stacked[k] @ bases[k], 0.0, atol=1e-12)
    # A row 1e-3 off a subspace at 1e8 from the origin: ||x||^2 - ||Q^T x||^2
    # would keep nothing of it.
    Q = np.eye(3)[:, :2]
    far = np.array([[1e8, 1e8, 1e-3]])
    np.testing.assert_allclose(residuals_to_subspace(far, Q), [[0.0, 0.0, 1e-3]], atol=1e-7)
    assert np.sqrt(max(np.sum(far**2) - np.sum((far @ Q) ** 2), 0.0)) != pytest.approx(1e-3, rel=0.1)


def test_affine_hull_fits_mean_and_directions():
    rng = np.random.default_rng(12)
    mean = rng.normal(size=9)
    directions = np.linalg.qr(rng.normal(size=(9, 2)))[0]
    rows = mean + rng.normal(size=(40, 2)) @ directions.T
    hull = affine_hull(rows, 2)
    assert isinstance(hull, AffineHull)
    np.testing.assert_allclose(hull.mean, rows.mean(axis=0))
    np.testing.assert_allclose(principal_angles(hull.basis, directions), 0.0, atol=1e-7)
    assert hull.residual_energy == pytest.approx(0.0, abs=1e-20)
    assert hull.energy == pytest.approx(np.sum((rows - rows.mean(axis=0)) ** 2))
    # The coordinates are the left singular vectors: rows = mean + coords S V^T.
    s = hull.singular_values[:2]
    np.testing.assert_allclose(hull.mean + (hull.coordinates * s) @ hull.basis.T, rows, atol=1e-10)
    noisy = affine_hull(rows + 0.01 * rng.normal(size=rows.shape), 1)
    assert noisy.residual_energy == pytest.approx(np.sum(noisy.singular_values[1:] ** 2))
    assert noisy.basis.shape == (9, 1) and noisy.coordinates.shape == (40, 1)


@pytest.mark.parametrize("shape", [(300, 12), (5, 40), (3, 6, 30)])
def test_gram_basis_spans_the_leading_singular_vectors(shape):
    rng = np.random.default_rng(13)
    rows = rng.normal(size=shape) * np.linspace(10, 1, shape[-1])
    basis = gram_basis(rows, 3)
    assert basis.shape == (*shape[:-2], shape[-1], 3)
    for k in np.ndindex(shape[:-2]):
        np.testing.assert_allclose(basis[k].T @ basis[k], np.eye(3), atol=1e-9)
        leading = np.linalg.svd(rows[k], full_matrices=False)[2][:3].T
        np.testing.assert_allclose(principal_angles(basis[k], leading, assume_orthonormal=True), 0, atol=1e-6)


def test_gram_basis_leaves_rounding_directions_out_of_wide_rows():
    rng = np.random.default_rng(14)
    rows = rng.normal(size=(6, 2)) @ rng.normal(size=(2, 50))  # rank 2, wide
    basis = gram_basis(rows, 4)
    np.testing.assert_allclose(basis[:, 2:], 0.0)
    np.testing.assert_allclose(basis[:, :2].T @ basis[:, :2], np.eye(2), atol=1e-9)


def test_too_small_for_subspace():
    labels = np.array([0, 0, 0, 0, 2, 2, 2, 2, 2, -1, -1])
    sizes = too_small_for_subspace(labels, 4)
    np.testing.assert_array_equal(sizes.segments, [0, 2])
    np.testing.assert_array_equal(sizes.counts, [4, 5])
    np.testing.assert_array_equal(sizes.too_small, [True, False])
    per_segment = too_small_for_subspace(labels, {0: 3, 2: 5})
    np.testing.assert_array_equal(per_segment.too_small, [False, True])
    assert too_small_for_subspace(np.full(3, -1), 4).segments.size == 0


def test_blocks_cover_the_rows_within_the_budget():
    from skchain.utils import BLOCK_ENTRIES, blocks

    slices = blocks(10, BLOCK_ENTRIES // 3)
    assert [s.stop - s.start for s in slices] == [3, 3, 3, 1]
    assert blocks(4, 10 * BLOCK_ENTRIES) == [slice(i, i + 1) for i in range(4)]
    assert blocks(0, 5) == []


@pytest.mark.parametrize("case", ["pixels", "duplicated", "zero_row", "exact"])
def test_leave_one_out_bisection_stops_early_only_where_later_steps_change_nothing(monkeypatch, case):
    from skchain.subspace import _leave_one_out, leave_one_out_residuals

    rng = np.random.default_rng(1)
    rows = 300.0 * rng.normal(size=(25, 4)) @ rng.normal(size=(4, 80))
    if case != "exact":
        rows += rng.normal(size=rows.shape)
    if case == "duplicated":
        rows[5] = rows[6]
    if case == "zero_row":
        rows[0] = 0.0
    early = leave_one_out_residuals(rows, 4)
    monkeypatch.setattr(_leave_one_out, "_SETTLED_FROM", _leave_one_out._BISECTIONS)
    np.testing.assert_array_equal(early, leave_one_out_residuals(rows, 4))


def test_leave_one_out_residuals_equal_refitting_without_each_row():
    from skchain.subspace import distances_to_subspaces, leave_one_out_residuals, subspace_basis

    rng = np.random.default_rng(0)
    rows = rng.normal(size=(12, 4)) @ rng.normal(size=(4, 20)) + 0.1 * rng.normal(size=(12, 20))
    rows[3] += 3.0 * rng.normal(size=20)  # a row that turns a direction of the fit towards it
    refitted = [
        distances_to_subspaces(rows[[i]], [subspace_basis(np.delete(rows, i, axis=0), 4)])[0, 0]
        for i in range(len(rows))
    ]
    left_out, basis = leave_one_out_residuals(rows, 4, return_basis=True)
    np.testing.assert_allclose(left_out, refitted, rtol=1e-6)
    np.testing.assert_array_equal(left_out, leave_one_out_residuals(rows, 4))
    full = subspace_basis(rows, 4)
    np.testing.assert_allclose(basis @ basis.T, full @ full.T, atol=1e-12)
    plain = distances_to_subspaces(rows, [full])[:, 0]
    assert np.all(left_out >= plain - 1e-9) and left_out[3] > 1.5 * plain[3]
