"""The largest and smallest singular values of a stack of small matrices, by one-sided Jacobi
rotations (Hestenes 1958; Demmel & Veselić 1992), compiled: the condition number of the
wrench matrix at every instant of a path (:func:`elastokin.model.kinematics.condition_number`).

LAPACK's SVD, called once per 6 × 6 matrix through numpy's stacked ``svd``, spends most of
its time outside the arithmetic (about 13 µs a matrix, measured); the rotations here take a
few. One-sided Jacobi is also the more accurate method: it finds every singular value, the
smallest included, to a relative accuracy of a few ε times the condition of the matrix with
its columns scaled to unit length (Demmel & Veselić, Thm. 4.2), where a bidiagonal SVD is
accurate to ε relative to the largest.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit

__all__ = ["extreme_singular_values"]

#: Sweeps over all column pairs before giving up (convergence is quadratic: a 6 × 6 matrix
#: needs 5–8).
MAX_SWEEPS = 60


@njit(cache=True)
def extreme_singular_values(W):
    """(n, 2): the largest and the smallest singular value of each matrix of ``W`` (n, r, c).

    The columns of each matrix (its rows if r < c) are rotated pairwise until they are
    orthogonal to working precision, |x_pᵀ x_q| ≤ m ε ‖x_p‖ ‖x_q‖ for vectors of length m;
    the singular values are then their norms. A matrix with a non-finite entry gives NaN; an
    exactly zero column stays exactly zero (smallest singular value 0).
    """
    n, r, c = W.shape
    tall = r >= c
    k_vec, m = (c, r) if tall else (r, c)
    out = np.empty((n, 2))
    X = np.empty((k_vec, m))
    norm2 = np.empty(k_vec)
    tol = m * np.finfo(np.float64).eps
    for s in range(n):
        finite = True
        for i in range(k_vec):
            for j in range(m):
                x = W[s, j, i] if tall else W[s, i, j]
                X[i, j] = x
                if not np.isfinite(x):
                    finite = False
        if not finite:
            out[s, 0] = np.nan
            out[s, 1] = np.nan
            continue
        for _ in range(MAX_SWEEPS):
            rotated = False
            # the squared norms, fresh each sweep and updated by each rotation within it
            for i in range(k_vec):
                acc = 0.0
                for j in range(m):
                    acc += X[i, j] * X[i, j]
                norm2[i] = acc
            for p in range(k_vec - 1):
                for q in range(p + 1, k_vec):
                    alpha = norm2[p]
                    beta = norm2[q]
                    gamma = 0.0
                    for j in range(m):
                        gamma += X[p, j] * X[q, j]
                    if abs(gamma) <= tol * np.sqrt(alpha) * np.sqrt(beta):
                        continue
                    rotated = True
                    # the rotation that makes columns p and q orthogonal (the smaller angle)
                    zeta = (beta - alpha) / (2.0 * gamma)
                    if abs(zeta) < 1e150:
                        t = 1.0 / (abs(zeta) + np.sqrt(1.0 + zeta * zeta))
                    else:                       # ζ² would overflow: t → 1 / 2|ζ|
                        t = 0.5 / abs(zeta)
                    if zeta < 0.0:
                        t = -t
                    cs = 1.0 / np.sqrt(1.0 + t * t)
                    sn = cs * t
                    for j in range(m):
                        xp = X[p, j]
                        xq = X[q, j]
                        X[p, j] = cs * xp - sn * xq
                        X[q, j] = sn * xp + cs * xq
                    norm2[p] = alpha - t * gamma
                    norm2[q] = beta + t * gamma
            if not rotated:
                break
        largest = 0.0
        smallest = np.inf
        for i in range(k_vec):
            acc = 0.0
            for j in range(m):
                acc += X[i, j] * X[i, j]
            sigma = np.sqrt(acc)
            largest = max(largest, sigma)
            smallest = min(smallest, sigma)
        out[s, 0] = largest
        out[s, 1] = smallest
    return out
