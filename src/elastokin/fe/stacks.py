"""Two layouts shared by the link tables: a link matrix as a stack of length-power blocks, and
an element's recovery rows placed at a link's stress stations."""

from __future__ import annotations

import numpy as np

from .arrow import lower_band

__all__ = ["power_stack", "station_matrix"]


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
