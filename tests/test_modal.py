"""The modal solver against a problem with a known spectrum, and its refusal of singular ones."""

import numpy as np
import pytest

from elastokin.errors import SingularConfigurationError
from elastokin.solve.modal import WHOLE_SPECTRUM_UP_TO, natural_frequencies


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


@pytest.mark.parametrize("n", [40, WHOLE_SPECTRUM_UP_TO + 30], ids=["whole", "subset"])
def test_frequencies_alone_of_a_spring_chain(n):
    # without modes, small blocks take their whole spectrum, larger ones the subset
    K, M, w = spring_chain(n)
    np.testing.assert_allclose(natural_frequencies(K, M, 10), w[:10] / (2 * np.pi), rtol=1e-12)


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


def _two_chains(n1, n2, k1=1e3, k2=7e3):
    """Two spring chains side by side, uncoupled, their DOF interleaved: the spectrum is the
    union of the two closed forms of :func:`spring_chain`."""
    K1, M1, w1 = spring_chain(n1, k1)
    K2, M2, w2 = spring_chain(n2, k2)
    n = n1 + n2
    K, M = np.zeros((n, n)), np.zeros((n, n))
    first = np.sort(np.random.default_rng(1).choice(n, n1, replace=False))
    second = np.setdiff1d(np.arange(n), first)
    K[np.ix_(first, first)], M[np.ix_(first, first)] = K1, M1
    K[np.ix_(second, second)], M[np.ix_(second, second)] = K2, M2
    return K, M, np.sort(np.r_[w1, w2]), first, second


def test_uncoupled_parts_are_solved_apart_and_give_the_whole_spectrum():
    # the union of the two chains' closed-form spectra, frequencies and M-normalised modes
    K, M, w, *_ = _two_chains(30, 9)
    f, A = natural_frequencies(K, M, 12, modes=True)
    np.testing.assert_allclose(f, w[:12] / (2 * np.pi), rtol=1e-12)
    np.testing.assert_allclose(A.T @ M @ A, np.eye(12), atol=1e-12)
    np.testing.assert_allclose(K @ A, M @ A * (2 * np.pi * f) ** 2, rtol=0,
                               atol=1e-9 * np.abs(K @ A).max())


def test_kept_blocks_are_found_anew_where_an_entry_couples_them():
    # a path whose second pose couples the two chains: the blocks kept from the first pose
    # no longer hold, and the frequencies must be those of the whole coupled pencil
    from elastokin.solve.modal import UncoupledBlocks

    K, M, w, first, second = _two_chains(20, 11)
    blocks = UncoupledBlocks()
    np.testing.assert_allclose(natural_frequencies(K, M, 6, blocks=blocks), w[:6] / (2 * np.pi),
                               rtol=1e-12)
    assert len(blocks.blocks) == 2
    i, j = first[3], second[4]
    K[i, i] += 300.0
    K[j, j] += 300.0
    K[i, j] = K[j, i] = -300.0                 # a spring between the two chains
    whole = np.sqrt(np.linalg.eigvalsh(np.linalg.solve(M, K))[:6]) / (2 * np.pi)
    np.testing.assert_allclose(natural_frequencies(K, M, 6, blocks=blocks), np.sort(whole),
                               rtol=1e-10)
    assert len(blocks.blocks) == 1
