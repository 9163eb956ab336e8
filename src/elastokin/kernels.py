"""Compiled kernels of the solver: banded Cholesky of the link blocks, the Schur complement
onto the platform, the back substitution, and the products through the links.

These are the loops that numpy cannot batch (a banded factorization is a recurrence along the
band). They are compiled by numba (``@njit(cache=True)``: the machine code is cached on disk
beside this file, so only the very first run of an installation compiles); numba is imported
here only, and this module only where a kernel is called, so ``import elastokin`` stays cheap.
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
A block-arrow matrix (see :mod:`elastokin.arrow`) is here ``head`` (h, h), ``coupling``
(n_b, n, h) and ``band`` (n_b, n, w + 1): body k is a band matrix D_k coupled to the head by
B_k. With D_k = L_k L_kᵀ and W_k = L_k⁻¹ B_k, the Schur complement onto the head is
S = H − Σ W_kᵀ W_k, and A x = b is solved by

    z_k = L_k⁻¹ b_k,   S x_0 = b_0 − Σ W_kᵀ z_k,   x_k = L_k⁻ᵀ (z_k − W_k x_0).

Only the DOF of a link's last element couple to the platform, and the assembler orders them
last (:data:`elastokin.assembly.FIELD_ORDER`), so B_k and W_k (a forward substitution keeps
leading zeros) are zero above a row ``start``: the Schur complement costs O(w² h) per body,
independent of its size, and a factorization or a solve O(n w²). The recurrences of the
different bodies are independent; the factorization and the substitutions run them
interleaved, row by row across the bodies, so that the processor overlaps their latencies.

Status codes: 0 on success, else 1 + the index (in the flat head-then-bodies ordering) of the
pivot where the matrix was found not positive definite.
"""

from __future__ import annotations

import numpy as np

try:
    from numba import njit
except ImportError:                       # pragma: no cover - numba is a declared dependency
    def njit(*args, **kwargs):
        """No numba: run the kernels as plain Python."""
        if args and callable(args[0]):
            return args[0]
        return lambda fn: fn

__all__ = [
    "arrow_factor",
    "arrow_factor_solve",
    "arrow_matvec",
    "arrow_solve",
    "band_cholesky",
    "band_solve",
    "link_product_along",
    "link_products",
    "sym_band_matvec",
    "tip_blocks_to_arrow",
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


# --- the KED system ----------------------------------------------------------------------

@njit(cache=True)
def tip_blocks_to_arrow(blocks, n_f, w, T, head0):
    """The block-arrow matrix of the links' blocks in their tip coordinates.

    Row k of ``blocks`` (n_l, n_f (w + 1) + 3 n_f + 9) holds link k's free-free lower band
    (n_f, w + 1), its free-tip block C_k (n_f, 3) and its tip block P_k (3, 3), flattened.
    With the tip transfer matrices T_k (3, 6) (tip displacement = T_k h_0) the system matrix
    has B_k = C_k T_k and head H = head0 + Σ T_kᵀ P_k T_k.

    Returns (head (6, 6), coupling (n_l, n_f, 6), band (n_l, n_f, w + 1)).
    """
    n_l = blocks.shape[0]
    nb = n_f * (w + 1)
    band = np.empty((n_l, n_f, w + 1))
    coupling = np.zeros((n_l, n_f, 6))
    head = head0.copy()
    PT = np.empty((3, 6))
    for k in range(n_l):
        row = blocks[k]
        for i in range(n_f):
            for d in range(w + 1):
                band[k, i, d] = row[i * (w + 1) + d]
            for a in range(3):
                c = row[nb + 3 * i + a]
                if c != 0.0:
                    for j in range(6):
                        coupling[k, i, j] += c * T[k, a, j]
        for a in range(3):
            for j in range(6):
                acc = 0.0
                for b in range(3):
                    acc += row[nb + 3 * n_f + 3 * a + b] * T[k, b, j]
                PT[a, j] = acc
        for i in range(6):
            for j in range(6):
                acc = 0.0
                for a in range(3):
                    acc += T[k, a, i] * PT[a, j]
                head[i, j] += acc
    return head, coupling, band



@njit(cache=True)
def _gather_link(x, off, free, tip, T, z):
    """z (N,) = the link vector ζ = G x of one link: its free DOF from x[off:], its tip
    displacement T x_0 (T (3, 6)), zero elsewhere."""
    z[:] = 0.0
    for f in range(free.size):
        z[free[f]] = x[off + f]
    for i in range(3):
        u = 0.0
        for j in range(6):
            u += T[i, j] * x[j]
        z[tip[i]] = u


@njit(cache=True)
def _scatter_link(y, off, free, tip, T, out):
    """out += Gᵀ y for the link vector y (N,): its free DOF to out[off:], its tip force to the
    platform through Tᵀ."""
    for f in range(free.size):
        out[off + f] += y[free[f]]
    for j in range(6):
        acc = 0.0
        for i in range(3):
            acc += T[i, j] * y[tip[i]]
        out[j] += acc


@njit(cache=True)
def link_products(t, s, order, M_band, K_band, free, tip, T, M0, x_mass, x_damping,
                  x_stiffness, a, b):
    """M_q x_mass + C_q x_damping + K_q x_stiffness for Rayleigh C_q = a M_q + b K_q,
    multiplied through the links without forming M_q, K_q.

    With the link vector ζ = G q (free DOF of the link, tip displacement T h_0, the rest zero),
    a link contributes Gᵀ (diag(t) M̂ diag(t) ζ_m + diag(s) K̂ diag(s) ζ_k), for ζ_m of
    x_mass + a x_damping and ζ_k of x_stiffness + b x_damping, and the platform M_0 (x_mass +
    a x_damping)_0.

    The kernel holds a link vector in the order ``order`` of the link's DOF (field-major:
    narrow bands), so position i is link DOF order[i].

    Parameters
    ----------
    t, s : (n_l, N)            mass and stiffness scale vectors of every link (link DOF order)
    order : (N,) int           the kernel's order of the link DOF
    M_band, K_band : (N, w+1)  reference link matrices M̂, K̂ in that order, band storage
    free : (n_f,) int, tip : (3,) int   positions of the free and tip DOF in that order
    T : (n_l, 3, 6)            tip transfer matrices;  M0 : (6, 6) platform mass
    x_mass, x_damping, x_stiffness : (6 + n_l n_f,);  a (1/s), b (s) : float
    """
    n_l, N = t.shape
    n_f = free.size
    xm = x_mass + a * x_damping
    xk = x_stiffness + b * x_damping
    y = np.zeros_like(xm)
    zm = np.empty(N)
    zk = np.empty(N)
    ym = np.empty(N)
    yk = np.empty(N)
    for k in range(n_l):
        off = 6 + k * n_f
        _gather_link(xm, off, free, tip, T[k], zm)
        _gather_link(xk, off, free, tip, T[k], zk)
        for i in range(N):
            zm[i] *= t[k, order[i]]
            zk[i] *= s[k, order[i]]
            ym[i] = 0.0
            yk[i] = 0.0
        sym_band_matvec(M_band, zm, ym)
        sym_band_matvec(K_band, zk, yk)
        for i in range(N):
            ym[i] = t[k, order[i]] * ym[i] + s[k, order[i]] * yk[i]
        _scatter_link(ym, off, free, tip, T[k], y)
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += M0[i, j] * xm[j]
        y[i] += acc
    return y


@njit(cache=True)
def link_product_along(scale, order, band, free, tip, T, M0, X):
    """The rows A_k X[k] at every instant k of a history, for one system matrix A_q = Σ Gᵀ
    diag(c) Â diag(c) G (+ the platform's M_0 if given): the energy balance's products.

    Parameters
    ----------
    scale : (n_t, n_l, N)      the matrix's scale vectors (t for M̂, s for K̂), link DOF order
    order, free, tip           as :func:`link_products`;  band : (N, w+1) Â in that order
    T : (n_t, n_l, 3, 6)       tip transfer matrices
    M0 : (n_t, 6, 6) or (0, 6, 6)   platform mass (M), or empty (K)
    X : (n_t, 6 + n_l n_f)
    """
    n_t = X.shape[0]
    n_l, N = scale.shape[1], scale.shape[2]
    n_f = free.size
    Y = np.zeros_like(X)
    z = np.empty(N)
    y = np.empty(N)
    for k in range(n_t):
        x = X[k]
        out = Y[k]
        for m in range(n_l):
            off = 6 + m * n_f
            _gather_link(x, off, free, tip, T[k, m], z)
            for i in range(N):
                z[i] *= scale[k, m, order[i]]
                y[i] = 0.0
            sym_band_matvec(band, z, y)
            for i in range(N):
                y[i] *= scale[k, m, order[i]]
            _scatter_link(y, off, free, tip, T[k, m], out)
        if M0.shape[0] > 0:
            for i in range(6):
                acc = 0.0
                for j in range(6):
                    acc += M0[k, i, j] * x[j]
                out[i] += acc
    return Y
