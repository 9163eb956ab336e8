"""The layouts shared by the link tables: a link matrix as a stack of length-power blocks (the
link's, :func:`power_stack`, or each element's, :func:`element_power_stack`), each row laid
out by :func:`flattened`, and an element's recovery rows placed at a link's stress stations."""

from __future__ import annotations

import numpy as np

from .arrow import lower_band

__all__ = ["element_power_stack", "flattened", "power_stack", "station_matrix"]


def flattened(A, free, tip, w) -> np.ndarray:
    """The row layout of the stacks: a link matrix A (n, n) as [free-free lower band
    (n_f, w + 1), free-tip (n_f, 3), tip-tip (3, 3)], flattened (n_cols,)."""
    return np.concatenate([lower_band(A[np.ix_(free, free)], w).ravel(),
                           A[np.ix_(free, tip)].ravel(), A[np.ix_(tip, tip)].ravel()])


def power_stack(A_hat, c, e, free, tip, w) -> tuple[np.ndarray, np.ndarray]:
    """(powers (P,), stack (P, n_cols)): the blocks of diag(c L^e) Â diag(c L^e) as
    Σ_p L^p B_p, each row B_p laid out by :func:`flattened`."""
    exponent = e[:, None] + e[None, :]
    scaled = c[:, None] * A_hat * c[None, :]
    powers = np.unique(exponent[A_hat != 0])
    values, exponents = flattened(scaled, free, tip, w), flattened(exponent, free, tip, w)
    return powers, np.where(exponents == powers[:, None], values, 0.0)


def element_power_stack(A_hat, e, n_elements, dpn, n_dof, free, tip,
                        w) -> tuple[np.ndarray, np.ndarray]:
    """(powers (P,), stack (n_elements P, n_cols)): the element matrix Â (2 dpn, 2 dpn), whose
    entry (a, b) scales as L^(e_a + e_b), placed at element k (DOF k dpn … k dpn + 2 dpn - 1)
    of a link of ``n_elements`` elements and ``n_dof`` DOF, as Σ_p L_k^p G_{k,p}; row k P + p
    is G_{k,p} laid out by :func:`flattened`. An element whose free-free block is wider than
    the band ``w`` is refused (AssertionError).

    Each element's row is filled from the slots its block reaches, so the cost grows with
    the number of elements, not with its cube (a link matrix per element and power)."""
    exponent = e[:, None] + e[None, :]
    powers = np.unique(exponent[A_hat != 0])
    free, tip = np.arange(n_dof)[free], np.arange(n_dof)[tip]
    # the link-matrix entry each slot of a row holds: its flat index + 1 (0: none)
    entry = np.arange(1.0, n_dof * n_dof + 1.0).reshape(n_dof, n_dof)
    slot = flattened(entry, free, tip, w).astype(np.int64) - 1
    filled = np.flatnonzero(slot >= 0)
    row, col = np.divmod(slot[filled], n_dof)
    power_of = np.searchsorted(powers, exponent)
    stack = np.zeros((n_elements, powers.size, slot.size))
    for k in range(n_elements):
        a, b = row - k * dpn, col - k * dpn
        inside = (a >= 0) & (a < 2 * dpn) & (b >= 0) & (b < 2 * dpn)
        inside[inside] = A_hat[a[inside], b[inside]] != 0
        a, b = a[inside], b[inside]
        stack[k, power_of[a, b], filled[inside]] = A_hat[a, b]
    at_free = np.full(n_dof, -1)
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
