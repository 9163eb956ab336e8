"""Compiled kernels of the solver's linear algebra: banded Cholesky of the link blocks, the
Schur complement onto the platform and the back substitution (the products through the links,
which know the KED system's layout, are in :mod:`elastokin.fe.link_kernels`).

These are the loops that numpy cannot batch (a banded factorization is a recurrence along the
band). They are compiled by numba (``@njit(cache=True)``: the machine code is cached on disk
beside this file, so only the very first run of an installation compiles; :mod:`elastokin.jit`),
and this module is imported only where a kernel is called, so ``import elastokin`` stays cheap.
Without numba the same functions run as plain Python (correct, but slow).

Band storage
------------
A symmetric band matrix A (n × n, half-bandwidth w, A_ij = 0 for |i − j| > w) is held by its
lower band, column by column::

    band[i, d] = A[i + d, i],   i = 0 … n − 1,  d = 0 … w   (zero where i + d ≥ n)

so that column i of the lower triangle is the contiguous row ``band[i]`` (LAPACK's lower band
storage, transposed). Its Cholesky factor A = L Lᵀ has the same band and the same storage.

Block-arrow systems
-------------------
A block-arrow matrix (see :mod:`elastokin.fe.arrow`) is here ``head`` (h, h), ``coupling``
(n_b, n, h) and ``band`` (n_b, n, w + 1): body k is a band matrix D_k coupled to the head by
B_k. With D_k = L_k L_kᵀ and W_k = L_k⁻¹ B_k, the Schur complement onto the head is
S = H − Σ W_kᵀ W_k, and A x = b is solved by

    z_k = L_k⁻¹ b_k,   S x_0 = b_0 − Σ W_kᵀ z_k,   x_k = L_k⁻ᵀ (z_k − W_k x_0).

Only the DOF of a link's last element couple to the platform, and the assembler orders them
last (:data:`elastokin.fe.assembly.FIELD_ORDER`), so B_k and W_k (a forward substitution keeps
leading zeros) are zero above a row ``start``: the Schur complement costs O(w² h) per body,
independent of its size, and a factorization or a solve O(n w²). The recurrences of the
different bodies are independent; the factorization and the substitutions run them
interleaved, row by row across the bodies, so that the processor overlaps their latencies.

Status codes: 0 on success, else 1 + the index (in the flat head-then-bodies ordering) of the
pivot where the matrix was found not positive definite.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit

__all__ = [
    "arrow_factor",
    "arrow_factor_solve",
    "arrow_matvec",
    "arrow_solve",
    "band_cholesky",
    "band_solve",
    "sym_band_matvec",
]


# --- one band matrix --------------------------------------------------------------------

@njit(cache=True)
def band_cholesky(band):
    """Overwrite ``band`` (n, w + 1) with its Cholesky factor L (same storage), A = L Lᵀ.

    Returns 0, or 1 + the column where A is not positive definite (``band`` is then left
    partly factored).
    """
    n, w1 = band.shape
    for j in range(n):
        pivot = band[j, 0]
        if not pivot > 0.0:               # also catches NaN
            return j + 1
        pivot = np.sqrt(pivot)
        band[j, 0] = pivot
        reciprocal = 1.0 / pivot
        m = min(w1 - 1, n - 1 - j)
        for d in range(1, m + 1):
            band[j, d] *= reciprocal
        # right-looking update of the trailing block: A[j+r, j+c] −= L[j+r, j] L[j+c, j]
        for c in range(1, m + 1):
            lc = band[j, c]
            if lc != 0.0:
                for r in range(c, m + 1):
                    band[j + c, r - c] -= band[j, r] * lc
    return 0


@njit(cache=True)
def _batched_band_cholesky(band):
    """:func:`band_cholesky` of every body of ``band`` (n_b, n, w + 1) in place, column by
    column across the bodies (their independent recurrences overlap in the processor).

    Returns 0, or 1 + (body × n + column) of the first failure.
    """
    n_b, n, w1 = band.shape
    for j in range(n):
        m = min(w1 - 1, n - 1 - j)
        for k in range(n_b):
            pivot = band[k, j, 0]
            if not pivot > 0.0:
                return k * n + j + 1
            pivot = np.sqrt(pivot)
            band[k, j, 0] = pivot
            reciprocal = 1.0 / pivot
            for d in range(1, m + 1):
                band[k, j, d] *= reciprocal
        for k in range(n_b):
            for c in range(1, m + 1):
                lc = band[k, j, c]
                if lc != 0.0:
                    for r in range(c, m + 1):
                        band[k, j + c, r - c] -= band[k, j, r] * lc
    return 0


@njit(cache=True)
def _forward_columns(L, B, start):
    """B (n, m) ← L⁻¹ B in place, for B zero above row ``start``."""
    n, w1 = L.shape
    m = B.shape[1]
    for j in range(start, n):
        reciprocal = 1.0 / L[j, 0]
        for q in range(m):
            B[j, q] *= reciprocal
        for d in range(1, min(w1 - 1, n - 1 - j) + 1):
            lj = L[j, d]
            if lj != 0.0:
                for q in range(m):
                    B[j + d, q] -= lj * B[j, q]


@njit(cache=True)
def _forward(L, b):
    """b (n,) ← L⁻¹ b in place."""
    n, w1 = L.shape
    for j in range(n):
        bj = b[j] / L[j, 0]
        b[j] = bj
        if bj != 0.0:
            for d in range(1, min(w1 - 1, n - 1 - j) + 1):
                b[j + d] -= L[j, d] * bj


@njit(cache=True)
def _backward(L, b):
    """b (n,) ← L⁻ᵀ b in place."""
    n, w1 = L.shape
    for j in range(n - 1, -1, -1):
        acc = b[j]
        for d in range(1, min(w1 - 1, n - 1 - j) + 1):
            acc -= L[j, d] * b[j + d]
        b[j] = acc / L[j, 0]


@njit(cache=True)
def band_solve(L, b):
    """x (n,) with L Lᵀ x = b, from the factor L of :func:`band_cholesky`."""
    x = b.copy()
    _forward(L, x)
    _backward(L, x)
    return x


@njit(cache=True)
def sym_band_matvec(band, x, y):
    """y (n,) += A x for the symmetric band matrix A stored in ``band`` (n, w + 1)."""
    n, w1 = band.shape
    for i in range(n):
        xi = x[i]
        acc = band[i, 0] * xi
        for d in range(1, min(w1 - 1, n - 1 - i) + 1):
            a = band[i, d]
            acc += a * x[i + d]
            y[i + d] += a * xi
        y[i] += acc


# --- the small dense head ---------------------------------------------------------------

@njit(cache=True)
def _dense_cholesky(S):
    """S (h, h) ← its lower Cholesky factor in place; 0 or 1 + the failing pivot."""
    h = S.shape[0]
    for j in range(h):
        s = S[j, j]
        for k in range(j):
            s -= S[j, k] * S[j, k]
        if not s > 0.0:
            return j + 1
        s = np.sqrt(s)
        S[j, j] = s
        for i in range(j + 1, h):
            t = S[i, j]
            for k in range(j):
                t -= S[i, k] * S[j, k]
            S[i, j] = t / s
        for i in range(j):
            S[i, j] = 0.0
    return 0


@njit(cache=True)
def _dense_cholesky_solve(S, b):
    """b (h,) ← (S Sᵀ)⁻¹ b in place, S lower triangular."""
    h = b.size
    for i in range(h):
        t = b[i]
        for k in range(i):
            t -= S[i, k] * b[k]
        b[i] = t / S[i, i]
    for i in range(h - 1, -1, -1):
        t = b[i]
        for k in range(i + 1, h):
            t -= S[k, i] * b[k]
        b[i] = t / S[i, i]


# --- block-arrow systems ----------------------------------------------------------------

@njit(cache=True)
def arrow_factor(head, coupling, band):
    """Cholesky factorization of a block-arrow matrix through its Schur complement.

    Parameters
    ----------
    head : (h, h);  coupling : (n_b, n, h);  band : (n_b, n, w + 1)   (not modified)

    Returns
    -------
    L : (n_b, n, w + 1)     the bodies' band factors, D_k = L_k L_kᵀ
    W : (n_b, n, h)         L_k⁻¹ B_k (zero above ``start[k]``)
    start : (n_b,) int      first non-zero row of B_k
    S : (h, h)              lower Cholesky factor of the Schur complement H − Σ W_kᵀ W_k
    status : int            0, or 1 + the flat index of the first non-positive pivot
    """
    n_b, n, _ = band.shape
    h = head.shape[0]
    L = band.copy()
    W = np.zeros_like(coupling)
    start = np.full(n_b, n, dtype=np.int64)
    S = head.copy()
    status = _batched_band_cholesky(L)
    if status:
        return L, W, start, S, h + status
    for k in range(n_b):
        for i in range(n):
            nonzero = False
            for a in range(h):
                if coupling[k, i, a] != 0.0:
                    nonzero = True
                    break
            if nonzero:
                start[k] = i
                break
        W[k, start[k]:] = coupling[k, start[k]:]
        _forward_columns(L[k], W[k], start[k])
        for i in range(start[k], n):
            for a in range(h):
                wa = W[k, i, a]
                for c in range(a + 1):
                    S[a, c] -= wa * W[k, i, c]
    for a in range(h):
        for c in range(a):
            S[c, a] = S[a, c]
    status = _dense_cholesky(S)
    return L, W, start, S, status


@njit(cache=True)
def _batched_forward(L, X):
    """X (n_b, n) ← L_k⁻¹ X_k for every body k in place, row by row across the bodies."""
    n_b, n, w1 = L.shape
    for j in range(n):
        m = min(w1 - 1, n - 1 - j)
        for k in range(n_b):
            xj = X[k, j] / L[k, j, 0]
            X[k, j] = xj
            for d in range(1, m + 1):
                X[k, j + d] -= L[k, j, d] * xj


@njit(cache=True)
def _batched_backward(L, X):
    """X (n_b, n) ← L_k⁻ᵀ X_k for every body k in place, row by row across the bodies."""
    n_b, n, w1 = L.shape
    for j in range(n - 1, -1, -1):
        m = min(w1 - 1, n - 1 - j)
        for k in range(n_b):
            acc = X[k, j]
            for d in range(1, m + 1):
                acc -= L[k, j, d] * X[k, j + d]
            X[k, j] = acc / L[k, j, 0]


@njit(cache=True)
def arrow_solve(L, W, start, S, b):
    """x (N,) with A x = b (N,), from the factors of :func:`arrow_factor`."""
    n_b, n, h = W.shape
    x = b.copy()
    x0 = x[:h]
    z = x[h:].reshape((n_b, n))           # a view: the bodies' parts
    _batched_forward(L, z)
    for k in range(n_b):
        for i in range(start[k], n):
            zi = z[k, i]
            for a in range(h):
                x0[a] -= W[k, i, a] * zi
    _dense_cholesky_solve(S, x0)
    for k in range(n_b):
        for i in range(start[k], n):
            acc = 0.0
            for a in range(h):
                acc += W[k, i, a] * x0[a]
            z[k, i] -= acc
    _batched_backward(L, z)
    return x


@njit(cache=True)
def arrow_factor_solve(head, coupling, band, b):
    """(x, status): factor and solve A x = b (N,) in one call (one Newmark step)."""
    L, W, start, S, status = arrow_factor(head, coupling, band)
    if status:
        return b.copy(), status
    return arrow_solve(L, W, start, S, b), 0


@njit(cache=True)
def arrow_matvec(head, coupling, band, x):
    """A x for a block-arrow matrix in band storage and x (N,)."""
    n_b, n, _ = band.shape
    h = head.shape[0]
    y = np.zeros_like(x)
    for a in range(h):
        for c in range(h):
            y[a] += head[a, c] * x[c]
    for k in range(n_b):
        off = h + k * n
        xk = x[off:off + n]
        yk = y[off:off + n]
        sym_band_matvec(band[k], xk, yk)
        for i in range(n):
            acc = 0.0
            for a in range(h):
                B = coupling[k, i, a]
                acc += B * x[a]
                y[a] += B * xk[i]
            yk[i] += acc
    return y


@njit(cache=True)
def arrow_scaled_block(head, coupling, band, d, position, size):
    """The dense block (size, size) of diag(d) A diag(d) on the DOF with ``position[g] >= 0``
    (the flat index g of the head-then-bodies ordering goes to row and column
    ``position[g]``): the entries of A between those DOF, scattered from its arrow storage,
    each d_i A_ij d_j of the lower triangle (i ≥ j) in that order, mirrored. Exactly
    symmetric, so equally in C or Fortran order."""
    out = np.zeros((size, size))
    h = head.shape[0]
    for i in range(h):
        p = position[i]
        if p >= 0:
            for j in range(i + 1):            # the lower triangle, mirrored: symmetric
                q = position[j]
                if q >= 0:
                    v = d[i] * head[i, j] * d[j]
                    out[p, q] = v
                    out[q, p] = v
    n_b, n, w1 = band.shape
    for k in range(n_b):
        offset = h + k * n
        for i in range(n):
            g = offset + i
            p = position[g]
            if p < 0:
                continue
            for j in range(h):
                q = position[j]
                if q >= 0:
                    v = d[g] * coupling[k, i, j] * d[j]
                    out[p, q] = v
                    out[q, p] = v
            for dd in range(min(w1, n - i)):
                q = position[g + dd]
                if q >= 0:
                    v = d[g + dd] * band[k, i, dd] * d[g]
                    out[q, p] = v
                    out[p, q] = v
    return out


@njit(cache=True)
def arrow_couples(head, coupling, band, label):
    """Whether any non-zero entry of the arrow matrix couples two DOF of different ``label``
    (flat head-then-bodies ordering)."""
    h = head.shape[0]
    for i in range(h):
        for j in range(h):
            if head[i, j] != 0.0 and label[i] != label[j]:
                return True
    n_b, n, w1 = band.shape
    for k in range(n_b):
        offset = h + k * n
        for i in range(n):
            g = offset + i
            for j in range(h):
                if coupling[k, i, j] != 0.0 and label[g] != label[j]:
                    return True
            for dd in range(1, min(w1, n - i)):
                if band[k, i, dd] != 0.0 and label[g] != label[g + dd]:
                    return True
    return False
