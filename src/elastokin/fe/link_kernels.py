"""Compiled kernels of the KED system's layout: the links' blocks in tip coordinates as a
block-arrow matrix, and the products M q̈, C q̇, K q through the links at one instant or along
a whole history, without forming the system matrices.

Compiled by numba like :mod:`elastokin.fe.kernels` (band storage and block-arrow layout as
described there).
"""

from __future__ import annotations

import numpy as np

from .kernels import njit, sym_band_matvec

__all__ = ["link_product_along", "link_products", "tip_blocks_to_arrow"]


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


@njit(cache=True, nogil=True)
def rows_by_powers(zeta, Le, indptr, indices, data, row_power, row_out, powers, out):
    """out[i, row_out[r]] += Le[i]^powers[row_power[r]] · (R ζ_i)_r over the rows r of a sparse
    R (CSR: ``indptr``, ``indices``, ``data``), for link vectors zeta (n, N) with element
    lengths Le (n,), m: the strain recovery of :func:`elastokin.fe.recovery.recovered` in one
    pass, each power of an element length evaluated once, the zeros of R skipped (a station
    reads the DOF of two nodes of the link)."""
    lp = np.empty(powers.size)
    for i in range(zeta.shape[0]):
        for p in range(powers.size):
            lp[p] = Le[i] ** powers[p]
        for r in range(indptr.size - 1):
            acc = 0.0
            for j in range(indptr[r], indptr[r + 1]):
                acc += data[j] * zeta[i, indices[j]]
            out[i, row_out[r]] += lp[row_power[r]] * acc
