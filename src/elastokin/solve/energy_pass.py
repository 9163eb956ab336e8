"""The energy balance of a whole trajectory in one compiled pass (:func:`energy_terms`): the
products with M_q, K_q of every instant applied to the state of that instant and of its
neighbours, reduced to the per-step scalars of :func:`elastokin.solve.newmark.energy_balance`
(no (n_t, n_dof) products are kept). Each link's reference band is read once an instant for
the four vectors it meets there (:func:`_two_products_two_quadratics`).
"""

from __future__ import annotations

import numpy as np

from ..fe.kernels import njit
from ..fe.link_kernels import _gather_link, _scatter_link
from ..fe.system import SystemAssembler
from .compiled import _platform, _product, _spread, _term_scale
from .newmark import EnergyBalance, NewmarkResult, Rayleigh


@njit(cache=True)
def _two_products_two_quadratics(scale, order, band, free, tip, T, xa, xb, xp, xq, Z, Y,
                                 out_a, out_b):
    """out_a = A xa and out_b = A xb, and returns (xpᵀ A xp, xqᵀ A xq), for the link part
    A = Σ_links Gᵀ diag(c) Â diag(c) G of one instant (``scale`` c (n_l, N), Â the symmetric
    ``band``): each link's band is read once for the four vectors. Z (4, N) and Y (2, N) are
    work space."""
    n_l, N = scale.shape
    n_f = free.size
    w1 = band.shape[1]
    out_a[:] = 0.0
    out_b[:] = 0.0
    qp = 0.0
    qq = 0.0
    for m in range(n_l):
        off = 6 + m * n_f
        _gather_link(xa, off, free, tip, T[m], Z[0])
        _gather_link(xb, off, free, tip, T[m], Z[1])
        _gather_link(xp, off, free, tip, T[m], Z[2])
        _gather_link(xq, off, free, tip, T[m], Z[3])
        for i in range(N):
            c = scale[m, order[i]]
            for r in range(4):
                Z[r, i] *= c
            Y[0, i] = 0.0
            Y[1, i] = 0.0
        for i in range(N):
            za, zb, zp, zq = Z[0, i], Z[1, i], Z[2, i], Z[3, i]
            a0 = band[i, 0]
            acc_a, acc_b = a0 * za, a0 * zb
            acc_p, acc_q = 0.5 * a0 * zp, 0.5 * a0 * zq
            for d in range(1, min(w1 - 1, N - 1 - i) + 1):
                a = band[i, d]
                j = i + d
                acc_a += a * Z[0, j]
                Y[0, j] += a * za
                acc_b += a * Z[1, j]
                Y[1, j] += a * zb
                acc_p += a * Z[2, j]
                acc_q += a * Z[3, j]
            Y[0, i] += acc_a
            Y[1, i] += acc_b
            qp += 2.0 * zp * acc_p
            qq += 2.0 * zq * acc_q
        for i in range(N):
            c = scale[m, order[i]]
            Y[0, i] *= c
            Y[1, i] *= c
        _scatter_link(Y[0], off, free, tip, T[m], out_a)
        _scatter_link(Y[1], off, free, tip, T[m], out_b)
    return qp, qq


@njit(cache=True, nogil=True)
def energy_terms(U, V, A, loads, offset, k_first, k_last, terms, t, s, scale_column, order,
                 M_band, K_band, free, tip, transfer, platform_mass, ray_a, ray_b, axial, length,
                 Gr, gexp, pos, sh_M_band, sh_K_band, sh_root_m, sh_root_s, sh_plane,
                 joint_band):
    """The per-instant terms of the energy balance of instants ``k_first`` … ``k_last − 1``,
    added into ``terms`` (n_t, 7) (an instant adds to its own row and to the next one's):
    row k − ``offset`` of U, V, A and the ``loads`` holds instant k, and those of k − 1 and
    k + 1 must be there (offset 0 and all instants: one pass over whole histories).

    The columns of ``terms``: kinetic ½ u̇ᵀMu̇, strain ½ uᵀKu, the dissipated work of the step
    that ends at the instant, ½ (u_k − u_{k−1})ᵀ (C_{k−1} u̇_{k−1} + C_k u̇_k), the energy of the
    previous state under this instant's matrices, ½ u̇_{k−1}ᵀ M_k u̇_{k−1} + ½ u_{k−1}ᵀ K_k u_{k−1},
    the energy of this state under the previous instant's matrices, and the relative residual
    |M ü + C u̇ + K u − Q| / max(|M ü|, |C u̇|, |K u|, |Q|) of the equations of motion, and
    the work of the loads over the step that ends at the instant, ½ (u_k − u_{k−1})ᵀ (Q_{k−1} +
    Q_k) (the trapezoidal rule of :func:`elastokin.solve.newmark.energy_balance`).

    K is K_e + K_G when ``axial`` (n_t, n_l, n_e) holds element forces (shape (0, 0, 0): no
    geometric stiffness); the damping C = a M + b K_e is of the elastic stiffness. The shear
    terms of a Timoshenko link (``sh_*``) and the springs of compliant joints
    (``joint_band``) add to M and K as in :func:`newmark_steps`.
    """
    n_l, N = t.shape[1], scale_column.size
    tk = np.empty((n_l, N))
    sk = np.empty((n_l, N))
    unit = np.ones((n_l, N))
    n_terms = sh_M_band.shape[0]
    tj = np.empty((n_l, N))
    sj = np.empty((n_l, N))
    extra = np.empty(U.shape[1])
    geometric = axial.shape[0] > 0
    sink = np.empty(U.shape[1])
    n_t, n = terms.shape[0], U.shape[1]
    z = np.empty(N)
    y = np.empty(N)
    MV = np.empty(n)
    MA = np.empty(n)
    KU = np.empty(n)
    KV = np.empty(n)
    CV = np.empty(n)
    tmp = np.empty(n)
    norms = np.empty(4)
    Z = np.empty((4, N))
    Y = np.empty((2, N))
    for k in range(k_first, k_last):
        T = transfer[k]
        M0 = platform_mass[k]
        _spread(t[k], scale_column, tk)
        _spread(s[k], scale_column, sk)
        # the neighbours (this instant itself at the ends, where their forms are not used)
        row = k - offset                             # the instant's row in U, V, A, loads
        r_before = row - 1 if k > 0 else row
        r_after = row + 1 if k + 1 < n_t else row
        mass_before, mass_after = _two_products_two_quadratics(
            tk, order, M_band, free, tip, T, V[row], A[row], V[r_before], V[r_after], Z, Y, MV, MA)
        _platform(M0, V[row], MV)
        _platform(M0, A[row], MA)
        stiff_before, stiff_after = _two_products_two_quadratics(
            sk, order, K_band, free, tip, T, U[row], V[row], U[r_before], U[r_after], Z, Y, KU, KV)
        for j in range(n_terms):
            _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
            _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
            _product(tj, order, sh_M_band[j], free, tip, T, V[row], z, y, extra)
            MV += extra
            _product(tj, order, sh_M_band[j], free, tip, T, A[row], z, y, extra)
            MA += extra
            _product(sj, order, sh_K_band[j], free, tip, T, U[row], z, y, extra)
            KU += extra
        for j in range(joint_band.shape[0]):
            _product(unit, order, joint_band[j], free, tip, T, U[row], z, y, extra)
            KU += extra
        if geometric:
            _geometric(axial[k], length[k], Gr, gexp, pos, free, tip, T, U[row], z, y, KU)
        if ray_b != 0.0:
            for j in range(n_terms):
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                _product(sj, order, sh_K_band[j], free, tip, T, V[row], z, y, extra)
                KV += extra
            for j in range(joint_band.shape[0]):
                _product(unit, order, joint_band[j], free, tip, T, V[row], z, y, extra)
                KV += extra
        else:
            KV[:] = 0.0
        for i in range(n):
            CV[i] = ray_a * MV[i] + ray_b * KV[i]
        terms[k, 0] = 0.5 * _dot(V[row], MV)
        terms[k, 1] = 0.5 * _dot(U[row], KU)
        # dissipation: this instant's C u̇ enters the steps on either side of it
        if k > 0:
            work = 0.0
            for i in range(n):
                tmp[i] = U[row, i] - U[row - 1, i]
                work += tmp[i] * (loads[row - 1, i] + loads[row, i])
            terms[k, 2] += 0.5 * _dot(tmp, CV)
            terms[k, 6] = 0.5 * work
        if k + 1 < n_t:
            for i in range(n):
                tmp[i] = U[row + 1, i] - U[row, i]
            terms[k + 1, 2] += 0.5 * _dot(tmp, CV)
        # the previous and the next state under this instant's matrices: quadratic forms
        if k > 0:
            terms[k, 3] = 0.5 * (mass_before + _platform_quadratic(M0, V[row - 1])
                                 + stiff_before)
            if geometric:
                terms[k, 3] += 0.5 * _geometric(axial[k], length[k], Gr, gexp, pos, free, tip,
                                                T, U[row - 1], z, y, sink)
            for j in range(n_terms):
                _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                terms[k, 3] += 0.5 * (
                    _quadratic(tj, order, sh_M_band[j], free, tip, T, V[row - 1], z)
                    + _quadratic(sj, order, sh_K_band[j], free, tip, T, U[row - 1], z))
            for j in range(joint_band.shape[0]):
                terms[k, 3] += 0.5 * _quadratic(unit, order, joint_band[j], free, tip, T,
                                                U[row - 1], z)
        if k + 1 < n_t:
            terms[k + 1, 4] = 0.5 * (mass_after + _platform_quadratic(M0, V[row + 1])
                                     + stiff_after)
            if geometric:
                terms[k + 1, 4] += 0.5 * _geometric(axial[k], length[k], Gr, gexp, pos, free,
                                                    tip, T, U[row + 1], z, y, sink)
            for j in range(n_terms):
                _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                terms[k + 1, 4] += 0.5 * (
                    _quadratic(tj, order, sh_M_band[j], free, tip, T, V[row + 1], z)
                    + _quadratic(sj, order, sh_K_band[j], free, tip, T, U[row + 1], z))
            for j in range(joint_band.shape[0]):
                terms[k + 1, 4] += 0.5 * _quadratic(unit, order, joint_band[j], free, tip, T,
                                                    U[row + 1], z)
        r2 = 0.0
        norms[:] = 0.0
        for i in range(n):
            q = loads[row, i]
            r = MA[i] + CV[i] + KU[i] - q
            r2 += r * r
            norms[0] += MA[i] * MA[i]
            norms[1] += CV[i] * CV[i]
            norms[2] += KU[i] * KU[i]
            norms[3] += q * q
        scale = max(np.sqrt(norms.max()), np.finfo(np.float64).tiny)
        terms[k, 5] = np.sqrt(r2) / scale
    return terms


@njit(cache=True)
def _quadratic(scale, order, band, free, tip, T, x, z) -> float:
    """xᵀ (Σ_links Gᵀ diag(c) Â diag(c) G) x for one instant: the energy of a state without
    forming the product vector (each link's band read once)."""
    n_l, N = scale.shape
    n_f = free.size
    w1 = band.shape[1]
    total = 0.0
    for m in range(n_l):
        off = 6 + m * n_f
        _gather_link(x, off, free, tip, T[m], z)
        for i in range(N):
            z[i] *= scale[m, order[i]]
        for i in range(N):
            zi = z[i]
            acc = 0.5 * band[i, 0] * zi
            for d in range(1, min(w1 - 1, N - 1 - i) + 1):
                acc += band[i, d] * z[i + d]
            total += 2.0 * zi * acc
    return total


@njit(cache=True)
def _geometric(P, L, Gr, gexp, pos, free, tip, T, x, z, y, out) -> float:
    """out += Σ_links Gᵀ K_G,m G x for one instant, element by element (P (n_l, n_e) the
    element forces, L (n_l,) the element lengths, the element data of
    :class:`~elastokin.fe.assembly.GeometricTables`); returns xᵀ K_G,q x."""
    n_l, N = P.shape[0], z.size
    n_e, n_el = pos.shape
    n_f = free.size
    g = np.empty(n_el)
    total = 0.0
    for m in range(n_l):
        off = 6 + m * n_f
        _gather_link(x, off, free, tip, T[m], z)
        for i in range(N):
            y[i] = 0.0
        for i in range(n_el):
            g[i] = L[m] ** gexp[i]
        for e in range(n_e):
            for i in range(n_el):
                acc = 0.0
                for j in range(n_el):
                    acc += Gr[i, j] * g[j] * z[pos[e, j]]
                y[pos[e, i]] += P[m, e] * g[i] * acc
        for i in range(N):
            total += z[i] * y[i]
        _scatter_link(y, off, free, tip, T[m], out)
    return total


@njit(cache=True)
def _platform_quadratic(M0, x) -> float:
    acc = 0.0
    for i in range(6):
        for j in range(6):
            acc += x[i] * M0[i, j] * x[j]
    return acc


@njit(cache=True)
def _dot(x, y):
    acc = 0.0
    for i in range(x.size):
        acc += x[i] * y[i]
    return acc


def energy_balance_trajectory(asm: SystemAssembler, history: NewmarkResult, loads: np.ndarray,
                              damping: Rayleigh | None = None) -> EnergyBalance:
    """:func:`elastokin.solve.newmark.energy_balance` of a history of ``asm``, from one compiled
    pass (:func:`energy_terms`); equal to it to round-off."""
    U, V, A = history.displacement, history.velocity, history.acceleration
    terms = np.zeros((U.shape[0], 7))
    add_energy_terms(asm, damping, U, V, A, loads, 0, 0, U.shape[0], terms)
    return balance_of_terms(terms)


def add_energy_terms(asm: SystemAssembler, damping: Rayleigh | None, U, V, A, loads,
                     offset: int, k_first: int, k_last: int, terms: np.ndarray) -> None:
    """:func:`energy_terms` of instants ``k_first`` … ``k_last − 1`` of ``asm`` into
    ``terms``, from rows k − ``offset`` of U, V, A and ``loads``."""
    arr = asm.kernel_arrays
    ray_a, ray_b = (0.0, 0.0) if damping is None else (float(damping.a), float(damping.b))
    energy_terms(U, V, A, np.ascontiguousarray(loads, dtype=float), offset, k_first, k_last,
                 terms, arr.t, arr.s, arr.scale_column, arr.order, arr.M_band, arr.K_band,
                 arr.free, arr.tip, arr.transfer, arr.platform_mass, ray_a, ray_b,
                 arr.axial_force, arr.element_length, arr.Gr, arr.geometric_exponent,
                 arr.element_position, arr.shear_M_band, arr.shear_K_band, arr.shear_root_mass,
                 arr.shear_root_stiffness, arr.shear_plane, arr.joint_band)


def balance_of_terms(terms: np.ndarray) -> EnergyBalance:
    """The energy balance from the per-instant terms of :func:`energy_terms` (n_t, 7): the
    works summed along the path, the parametric work by the trapezoidal rule of the two
    frozen-state energies of each step."""
    kinetic, strain = terms[:, 0].copy(), terms[:, 1].copy()
    external = np.cumsum(terms[:, 6])
    dissipated = np.cumsum(terms[:, 2])
    energy = kinetic + strain
    step_work = 0.5 * ((terms[:, 3] - np.concatenate([[energy[0]], energy[:-1]]))
                       + (energy - terms[:, 4]))
    step_work[0] = 0.0
    parametric = np.cumsum(step_work)
    residual = energy - energy[0] - (external - dissipated + parametric)
    return EnergyBalance(kinetic, strain, external, dissipated, parametric, residual,
                         terms[:, 5].copy())
