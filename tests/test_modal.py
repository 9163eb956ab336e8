"""The modal solver against a problem with a known spectrum, and its refusal of singular ones."""

import numpy as np
import pytest

from elastokin.errors import SingularConfigurationError
from elastokin.solve.modal import natural_frequencies


def spring_chain(n, k=1e3, m=2.0):
    """n masses m in a fixed-fixed chain of n + 1 springs k: ω_j = 2 √(k/m) sin(jπ / 2(n+1))."""
    K = k * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    return K, m * np.eye(n), 2 * np.sqrt(k / m) * np.sin(np.arange(1, n + 1) * np.pi / (2 * (n + 1)))


def test_frequencies_and_modes_of_a_spring_chain():
    K, M, w = spring_chain(40)
    f, A = natural_frequencies(K, M, 5, modes=True)
    np.testing.assert_allclose(f, w[:5] / (2 * np.pi), rtol=1e-12)
    np.testing.assert_allclose(A.T @ M @ A, np.eye(5), atol=1e-12)
    np.testing.assert_allclose(A.T @ K @ A, np.diag((2 * np.pi * f) ** 2), rtol=1e-10, atol=1e-8)


def test_lowest_frequency_keeps_its_digits_in_a_stiff_problem():
    # a soft mode beside very stiff ones (λ_max/λ_1 ≈ 1e12): the direct generalized solver
    # loses ~ε·1e12 of λ_1; the inverted, scaled one keeps it to ~1e-13
    K = np.diag([1.0, *np.full(30, 1e12)])
    K[0, 1] = K[1, 0] = 1e-3
    M = np.eye(31)
    exact = np.sqrt(np.linalg.eigvalsh(K)[0]) / (2 * np.pi)
    assert natural_frequencies(K, M, 1)[0] == pytest.approx(exact, rel=1e-12)


def test_mechanism_is_an_error_not_a_zero_frequency():
    K, M, _ = spring_chain(5)
    K[0, :] = K[:, 0] = 0.0                       # first mass is held by nothing
    with pytest.raises(SingularConfigurationError, match="t = 0.5 s: .*singular"):
        natural_frequencies(K, M, 3, where="t = 0.5 s")
    K, M, _ = spring_chain(5)
    K[0, 0] = K[1, 1] = 1e3                       # free-free chain: a rigid-body mode
    with pytest.raises(SingularConfigurationError, match="not positive definite"):
        natural_frequencies(K, M, 3)
