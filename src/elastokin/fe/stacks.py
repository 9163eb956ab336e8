"""The layouts shared by the link tables: a link matrix as a stack of length-power blocks (the
link's, :func:`power_stack`, or each element's, :func:`element_power_stack`), and an element's
recovery rows placed at a link's stress stations."""

from __future__ import annotations

import numpy as np

from .arrow import lower_band

__all__ = ["element_power_stack", "power_stack", "station_matrix"]


def power_stack(A_hat, c, e, free, tip, w) -> tuple[np.ndarray, np.ndarray]:
    """(powers (P,), stack (P, n_cols)): the blocks of diag(c L^e) Â diag(c L^e) as
    Σ_p L^p B_p, each row B_p flattened as [free-free lower band (n_f, w + 1), free-tip
    (n_f, 3), tip-tip (3, 3)]."""
    exponent = e[:, None] + e[None, :]
    scaled = c[:, None] * A_hat * c[None, :]
    powers = np.unique(exponent[A_hat != 0])

    def flat(A):
        return np.concatenate([lower_band(A[np.ix_(free, free)], w).ravel(),
                               A[np.ix_(free, tip)].ravel(), A[np.ix_(tip, tip)].ravel()])

    values, exponents = flat(scaled), flat(exponent)
    return powers, np.where(exponents == powers[:, None], values, 0.0)


def element_power_stack(A_hat, e, n_elements, dpn, n_dof, free, tip,
                        w) -> tuple[np.ndarray, np.ndarray]:
    """(powers (P,), stack (n_elements P, n_cols)): the element matrix Â (2 dpn, 2 dpn), whose
    entry (a, b) scales as L^(e_a + e_b), placed at element k (DOF k dpn … k dpn + 2 dpn - 1)
    of a link of ``n_elements`` elements and ``n_dof`` DOF, as Σ_p L_k^p G_{k,p}; row k P + p
    is G_{k,p}
    flattened like :func:`power_stack`. An element whose free-free block is wider than the
    band ``w`` is refused (AssertionError).

    Each element's row is filled from the slots its block reaches, so the cost grows with
    the number of elements, not with its cube (a link matrix per element and power)."""
    exponent = e[:, None] + e[None, :]
    powers = np.unique(exponent[A_hat != 0])
    n = n_dof
    free, tip = np.arange(n)[free], np.arange(n)[tip]
    # the link-matrix entry each slot of a flattened row holds: its flat index + 1 (0: none)
    entry = np.arange(1.0, n * n + 1.0).reshape(n, n)
    slot = np.concatenate([lower_band(entry[np.ix_(free, free)], w).ravel(),
                           entry[np.ix_(free, tip)].ravel(),
                           entry[np.ix_(tip, tip)].ravel()]).astype(np.int64) - 1
    filled = np.flatnonzero(slot >= 0)
    row, col = np.divmod(slot[filled], n)
    power_of = np.searchsorted(powers, exponent)
    stack = np.zeros((n_elements, powers.size, slot.size))
    for k in range(n_elements):
        a, b = row - k * dpn, col - k * dpn
        inside = (a >= 0) & (a < 2 * dpn) & (b >= 0) & (b < 2 * dpn)
        inside[inside] = A_hat[a[inside], b[inside]] != 0
        a, b = a[inside], b[inside]
        stack[k, power_of[a, b], filled[inside]] = A_hat[a, b]
    at_free = np.full(n, -1)
    at_free[free] = np.arange(free.size)
    p = at_free[np.arange(n_elements)[:, None] * dpn + np.arange(2 * dpn)]   # (n_e, 2 dpn)
    both = (p[:, :, None] >= 0) & (p[:, None, :] >= 0) & (A_hat != 0)
    if np.any(np.abs(p[:, :, None] - p[:, None, :])[both] > w):
        raise AssertionError(f"an element's matrix is wider than the link's band (w = {w})")
    return powers, stack.reshape(n_elements * powers.size, slot.size)


def station_matrix(rows: np.ndarray, n_elements: int, spe: int, dpn: int) -> np.ndarray:
    """The recovery rows (spe + 1, 2 dpn) of an element placed at the stations of a link of
    ``n_elements`` elements with ``spe`` stations each and ``dpn`` DOF per node:
    (n_elements spe + 1, dpn (n_elements + 1))."""
    n_st = n_elements * spe + 1
    B = np.zeros((n_st, dpn * (n_elements + 1)))
    for e in range(n_elements):
        # the last element also contributes its far end (the spherical joint)
        k = spe + (1 if e == n_elements - 1 else 0)
        B[e * spe: e * spe + k, e * dpn:(e + 2) * dpn] = rows[:k]
    return B
