"""The extreme singular values of small matrices by one-sided Jacobi rotations, and the
condition number built on them, against matrices whose singular values are known exactly and
against LAPACK."""

import numpy as np
import pytest

from elastokin.model.kinematics import LAPACK_UP_TO, condition_number
from elastokin.model.singular_values import extreme_singular_values

# Sylvester's Hadamard matrices: H Hᵀ = n I with entries ±1, so H / √n is orthogonal, and for
# n = 4 its entries ±1/2 are exact in binary floating point.
H2 = np.array([[1.0, 1.0], [1.0, -1.0]])
H4 = np.kron(H2, H2)
H8 = np.kron(H2, H4)


def _orthogonal_times_diagonal(H, d):
    """Q diag(d) with Q = H / √n: singular values |d| exactly (Q is orthogonal)."""
    return H / np.sqrt(H.shape[0]) * d


def test_a_signed_permuted_diagonal_has_its_absolute_entries_as_singular_values():
    d = np.array([3.0, -0.5, 7.25, 1e-3, -2.0, 40.0])
    W = np.diag(d)[[4, 0, 5, 2, 1, 3]]
    largest, smallest = extreme_singular_values(W[None])[0]
    assert largest == 40.0 and smallest == 1e-3


@pytest.mark.parametrize("decades", [0, 4, 8, 12])
def test_a_graded_matrix_keeps_its_smallest_singular_value_to_relative_precision(decades):
    # H4/2 · diag(1, …, 10^-decades): the entries are exact, the singular values are the
    # diagonal. One-sided Jacobi finds the smallest to a few ε relative however small it is
    # (Demmel & Veselić 1992, Thm. 4.2: the scaled matrix H4/2 is orthogonal).
    d = np.logspace(0, -decades, 4)
    W = H4 / 2 * d
    largest, smallest = extreme_singular_values(W[None])[0]
    assert largest == pytest.approx(d[0], rel=4e-16)
    assert smallest == pytest.approx(d[-1], rel=4e-15)


def test_an_eight_by_eight_orthogonal_times_diagonal_matrix():
    rng = np.random.default_rng(3)
    d = rng.uniform(0.1, 10.0, 8)
    W = _orthogonal_times_diagonal(H8, d)
    largest, smallest = extreme_singular_values(W[None])[0]
    np.testing.assert_allclose([largest, smallest], [d.max(), d.min()], rtol=1e-14)


def test_tall_and_wide_matrices_give_the_singular_values_of_their_transposes():
    rng = np.random.default_rng(4)
    tall = rng.normal(size=(50, 6, 4))
    wide = np.ascontiguousarray(tall.transpose(0, 2, 1))
    np.testing.assert_allclose(extreme_singular_values(tall), extreme_singular_values(wide),
                               rtol=1e-13)
    sigma = np.linalg.svd(tall, compute_uv=False)
    np.testing.assert_allclose(extreme_singular_values(tall), sigma[:, [0, -1]], rtol=1e-12)


def test_random_well_conditioned_matrices_agree_with_lapack():
    rng = np.random.default_rng(5)
    W = rng.normal(size=(2000, 6, 6)) + 6.0 * np.eye(6)        # condition numbers ≈ 2…10
    sigma = np.linalg.svd(W, compute_uv=False)
    assert sigma[:, 0].max() / sigma[:, -1].min() < 100
    np.testing.assert_allclose(extreme_singular_values(W), sigma[:, [0, -1]], rtol=1e-13)


def _stacked(W, n):
    """W (k, r, c) repeated to a stack of n ≥ k matrices, W first."""
    return np.concatenate([W, np.broadcast_to(W[:1], (n - W.shape[0],) + W.shape[1:])])


# condition_number takes LAPACK's SVD for small stacks and the rotations for large ones: each
# property below holds on both paths
BOTH_PATHS = pytest.mark.parametrize("n", [3, LAPACK_UP_TO + 1], ids=["lapack", "rotations"])


@BOTH_PATHS
def test_a_zero_column_is_exactly_singular_and_a_non_finite_entry_gives_nan(n):
    W = np.tile(np.eye(6), (3, 1, 1))
    W[1, :, 2] = 0.0
    W[2, 3, 3] = np.nan
    kappa = condition_number(_stacked(W, n))[:3]
    assert kappa[0] == 1.0 and kappa[1] == np.inf and np.isnan(kappa[2])


@BOTH_PATHS
def test_condition_number_of_orthogonal_times_diagonal_matrices(n):
    # Q diag(d) has the singular values |d| (Q = H8/√8 orthogonal), so κ = max|d| / min|d|
    rng = np.random.default_rng(6)
    d = rng.uniform(0.1, 10.0, (n, 8))
    W = H8 / np.sqrt(8.0) * d[:, None, :]
    np.testing.assert_allclose(condition_number(W), d.max(axis=1) / d.min(axis=1),
                               rtol=1e-13)


@BOTH_PATHS
def test_condition_number_keeps_the_leading_shape_of_the_stack(n):
    W = np.broadcast_to(_orthogonal_times_diagonal(H4, [2.0, 1.0, 0.5, 0.25]), (n, 2, 4, 4))
    np.testing.assert_allclose(condition_number(W), np.full((n, 2), 8.0), rtol=1e-14)
