"""The whole trajectory of a case in compiled code: Newmark-β steps of the KED system and the
terms of its energy balance, with no Python per step.

Each step does what :func:`elastokin.solve.newmark.integrate` does with a
:class:`~elastokin.fe.ked_step.KedStep` (the same kernels, called from one compiled loop):

1. the effective matrix K̂ = (a_0 + a_1 α) M_q + (1 + a_1 β_R) K_q, with Rayleigh C_q = α M_q +
   β_R K_q, from the element-length powers of the instant and the stacked reference blocks
   (one small product, :func:`elastokin.fe.link_kernels.tip_blocks_to_arrow`);
2. the right-hand side Q̂ = Q_{n+1} + M_q (a_0 u_n + a_2 u̇_n + a_3 ü_n) + C_q (a_1 u_n + a_4 u̇_n +
   a_5 ü_n), multiplied through the links (:func:`elastokin.fe.link_kernels.link_products`);
3. the banded Cholesky factorization of the links and of the Schur complement onto the
   platform, and the solve (:func:`elastokin.fe.kernels.arrow_factor_solve`);
4. the Newmark update of ü and u̇ (Bathe §9.2.4; notation of :mod:`elastokin.solve.newmark`).

:func:`energy_terms` is the energy balance's one pass over the history: the products with M_q,
K_q of every instant applied to the state of that instant and of its neighbours, reduced to the
per-step scalars of :func:`elastokin.solve.newmark.energy_balance` (no (n_t, n_dof) products
are kept).
"""

from __future__ import annotations

import numpy as np

from ..errors import SingularConfigurationError
from ..fe.kernels import arrow_factor_solve, njit, sym_band_matvec
from ..fe.link_kernels import _gather_link, _scatter_link, link_products, tip_blocks_to_arrow
from ..fe.system import SystemAssembler
from .newmark import EnergyBalance, NewmarkResult, Rayleigh


@njit(cache=True)
def newmark_steps(first, last, U, V, A, loads, length_powers, weights_of_powers, stack, n_f, w,
                  transfer, platform_mass, t, s, scale_column, order, M_band, K_band, free,
                  tip, c, c_mass, ray_a, ray_b, sh_M_band, sh_K_band, sh_root_m, sh_root_s,
                  sh_plane, joint_band):
    """Steps ``first`` … ``last − 1`` → ``first + 1`` … ``last`` of the Newmark integration of
    the KED system, in place in U, V, A (n_t, n_dof), from the state in row ``first``.

    ``c`` holds a_0 … a_5, dt (1 − γ), dt γ; ``weights_of_powers`` (P,) the weights of the
    stiffness and mass powers in K̂; ``c_mass`` the weight of M_q in K̂ (for the platform's
    mass); ``t``, ``s`` (n_t, n_l, dpn) the scale vectors per node, spread over the link DOF
    by ``scale_column`` (:func:`_spread`). The shear terms of a Timoshenko link (``sh_*``, none for Euler-Bernoulli: shape
    (0, ...)) add their products with the scale vectors t_j = t √a_j (:func:`_term_scale`),
    the springs of compliant joints (``joint_band``, none: shape (0, ...)) their damping
    b K_J with scale 1. Returns (0, 0) or (the step, 1 + the pivot) where K̂ was not positive definite.
    """
    n = U.shape[1]
    zero = np.zeros(n)
    zero66 = np.zeros((6, 6))
    n_l, N = t.shape[1], scale_column.size
    tk = np.empty((n_l, N))
    sk = np.empty((n_l, N))
    tj = np.empty((n_l, N))
    sj = np.empty((n_l, N))
    unit = np.ones((n_l, N))
    zj = np.empty(N)
    yj = np.empty(N)
    spring = np.empty(U.shape[1])
    n_l, P = length_powers.shape[1], length_powers.shape[2]
    weights = np.empty((n_l, P))
    xm = np.empty(n)
    xd = np.empty(n)
    inertia = np.empty(n)
    u = U[first].copy()
    v = V[first].copy()
    a = A[first].copy()
    for k in range(first + 1, last + 1):
        _spread(t[k], scale_column, tk)
        _spread(s[k], scale_column, sk)
        for m in range(n_l):
            for p in range(P):
                weights[m, p] = length_powers[k, m, p] * weights_of_powers[p]
        blocks = np.dot(weights, stack)
        head, coupling, band = tip_blocks_to_arrow(blocks, n_f, w, transfer[k],
                                                   c_mass * platform_mass[k])
        for i in range(n):
            inertia[i] = c[2] * v[i] + c[3] * a[i]
            xm[i] = c[0] * u[i] + inertia[i]
            xd[i] = c[1] * u[i] + c[4] * v[i] + c[5] * a[i]
        # the products of the terms summed first, then the load: the order of KedStep.apply
        # and newmark.integrate, so that the two paths agree to the last bit
        y = link_products(tk, sk, order, M_band, K_band, free, tip, transfer[k],
                          platform_mass[k], xm, xd, zero, ray_a, ray_b)
        for j in range(sh_M_band.shape[0]):
            _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
            _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
            y += link_products(tj, sj, order, sh_M_band[j], sh_K_band[j], free, tip,
                               transfer[k], zero66, xm, xd, zero, ray_a, ray_b)
        for j in range(joint_band.shape[0] if ray_b != 0.0 else 0):
            # the springs: stiffness only and constant (scale 1), so in the right-hand side
            # only as the damping b K_J of the velocity terms: one band product
            _product(unit, order, joint_band[j], free, tip, transfer[k], xd, zj, yj, spring)
            for i in range(n):
                y[i] += ray_b * spring[i]
        rhs = loads[k] + y
        x, status = arrow_factor_solve(head, coupling, band, rhs)
        if status:
            return k, status
        for i in range(n):
            a_new = c[0] * (x[i] - u[i]) - inertia[i]
            v[i] = v[i] + (c[6] * a[i] + c[7] * a_new)
            u[i] = x[i]
            a[i] = a_new
        U[k] = u
        V[k] = v
        A[k] = a
    return 0, 0


@njit(cache=True)
def static_states(loads, length_powers, weights_of_powers, stack, n_f, w, transfer):
    """The quasi-static states K_q(t_k)⁻¹ Q_q(t_k) at every instant, (n_t, n_dof), with the
    stiffness of the powers weighted by ``weights_of_powers`` (1 for the stiffness powers, 0
    for the mass powers). Returns (states, 0) or (states, 1 + k) at the first instant k whose
    stiffness is not positive definite."""
    n_t, n = loads.shape
    n_l, P = length_powers.shape[1], length_powers.shape[2]
    weights = np.empty((n_l, P))
    zero = np.zeros((6, 6))
    U = np.zeros((n_t, n))
    for k in range(n_t):
        for m in range(n_l):
            for p in range(P):
                weights[m, p] = length_powers[k, m, p] * weights_of_powers[p]
        blocks = np.dot(weights, stack)
        head, coupling, band = tip_blocks_to_arrow(blocks, n_f, w, transfer[k], zero)
        x, status = arrow_factor_solve(head, coupling, band, loads[k])
        if status:
            return U, 1 + k
        U[k] = x
    return U, 0


@njit(cache=True)
def _spread(per_node, column, out):
    """out (n_l, N) = the per-node scale vectors (n_l, dpn) of an instant on every link DOF:
    column[i] the node DOF of entry i, −1 for the joint node's entries (scale 0)."""
    n_l, N = out.shape
    for m in range(n_l):
        for i in range(N):
            out[m, i] = per_node[m, column[i]] if column[i] >= 0 else 0.0


@njit(cache=True)
def _term_scale(scale, root, j, plane, out):
    """out (n_l, N) = the scale vectors (n_l, N) of an instant times the root weight (n_l, J,
    3) of shear term j in each link DOF's bending plane."""
    n_l, N = scale.shape
    for m in range(n_l):
        for i in range(N):
            out[m, i] = scale[m, i] * root[m, j, plane[i]]


@njit(cache=True)
def _product(scale, order, band, free, tip, T, x, z, y, out):
    """out = Σ_links Gᵀ diag(c) Â diag(c) G x for one instant (the link part of A_q x)."""
    n_l, N = scale.shape
    n_f = free.size
    out[:] = 0.0
    for m in range(n_l):
        off = 6 + m * n_f
        _gather_link(x, off, free, tip, T[m], z)
        for i in range(N):
            z[i] *= scale[m, order[i]]
            y[i] = 0.0
        sym_band_matvec(band, z, y)
        for i in range(N):
            y[i] *= scale[m, order[i]]
        _scatter_link(y, off, free, tip, T[m], out)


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
def _platform(M0, x, out):
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += M0[i, j] * x[j]
        out[i] += acc


@njit(cache=True)
def _dot(x, y):
    acc = 0.0
    for i in range(x.size):
        acc += x[i] * y[i]
    return acc


@njit(cache=True)
def energy_terms(U, V, A, loads, t, s, scale_column, order, M_band, K_band, free, tip, transfer,
                 platform_mass, ray_a, ray_b, axial, length, Gr, gexp, pos, sh_M_band,
                 sh_K_band, sh_root_m, sh_root_s, sh_plane, joint_band):
    """The per-instant terms of the energy balance in one pass over the history.

    Returns ``terms`` (n_t, 7): kinetic ½ u̇ᵀMu̇, strain ½ uᵀKu, the dissipated work of the step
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
    n_t, n = U.shape
    z = np.empty(N)
    y = np.empty(N)
    MV = np.empty(n)
    MA = np.empty(n)
    KU = np.empty(n)
    KV = np.empty(n)
    CV = np.empty(n)
    tmp = np.empty(n)
    terms = np.zeros((n_t, 7))
    norms = np.empty(4)
    for k in range(n_t):
        T = transfer[k]
        M0 = platform_mass[k]
        _spread(t[k], scale_column, tk)
        _spread(s[k], scale_column, sk)
        _product(tk, order, M_band, free, tip, T, V[k], z, y, MV)
        _platform(M0, V[k], MV)
        _product(tk, order, M_band, free, tip, T, A[k], z, y, MA)
        _platform(M0, A[k], MA)
        _product(sk, order, K_band, free, tip, T, U[k], z, y, KU)
        for j in range(n_terms):
            _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
            _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
            _product(tj, order, sh_M_band[j], free, tip, T, V[k], z, y, extra)
            MV += extra
            _product(tj, order, sh_M_band[j], free, tip, T, A[k], z, y, extra)
            MA += extra
            _product(sj, order, sh_K_band[j], free, tip, T, U[k], z, y, extra)
            KU += extra
        for j in range(joint_band.shape[0]):
            _product(unit, order, joint_band[j], free, tip, T, U[k], z, y, extra)
            KU += extra
        if geometric:
            _geometric(axial[k], length[k], Gr, gexp, pos, free, tip, T, U[k], z, y, KU)
        if ray_b != 0.0:
            _product(sk, order, K_band, free, tip, T, V[k], z, y, KV)
            for j in range(n_terms):
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                _product(sj, order, sh_K_band[j], free, tip, T, V[k], z, y, extra)
                KV += extra
            for j in range(joint_band.shape[0]):
                _product(unit, order, joint_band[j], free, tip, T, V[k], z, y, extra)
                KV += extra
        else:
            KV[:] = 0.0
        for i in range(n):
            CV[i] = ray_a * MV[i] + ray_b * KV[i]
        terms[k, 0] = 0.5 * _dot(V[k], MV)
        terms[k, 1] = 0.5 * _dot(U[k], KU)
        # dissipation: this instant's C u̇ enters the steps on either side of it
        if k > 0:
            work = 0.0
            for i in range(n):
                tmp[i] = U[k, i] - U[k - 1, i]
                work += tmp[i] * (loads[k - 1, i] + loads[k, i])
            terms[k, 2] += 0.5 * _dot(tmp, CV)
            terms[k, 6] = 0.5 * work
        if k + 1 < n_t:
            for i in range(n):
                tmp[i] = U[k + 1, i] - U[k, i]
            terms[k + 1, 2] += 0.5 * _dot(tmp, CV)
        # the previous and the next state under this instant's matrices: quadratic forms
        if k > 0:
            terms[k, 3] = 0.5 * (_quadratic(tk, order, M_band, free, tip, T, V[k - 1], z)
                                 + _platform_quadratic(M0, V[k - 1])
                                 + _quadratic(sk, order, K_band, free, tip, T, U[k - 1], z))
            if geometric:
                terms[k, 3] += 0.5 * _geometric(axial[k], length[k], Gr, gexp, pos, free, tip,
                                                T, U[k - 1], z, y, sink)
            for j in range(n_terms):
                _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                terms[k, 3] += 0.5 * (
                    _quadratic(tj, order, sh_M_band[j], free, tip, T, V[k - 1], z)
                    + _quadratic(sj, order, sh_K_band[j], free, tip, T, U[k - 1], z))
            for j in range(joint_band.shape[0]):
                terms[k, 3] += 0.5 * _quadratic(unit, order, joint_band[j], free, tip, T,
                                                U[k - 1], z)
        if k + 1 < n_t:
            terms[k + 1, 4] = 0.5 * (_quadratic(tk, order, M_band, free, tip, T, V[k + 1], z)
                                     + _platform_quadratic(M0, V[k + 1])
                                     + _quadratic(sk, order, K_band, free, tip, T, U[k + 1], z))
            if geometric:
                terms[k + 1, 4] += 0.5 * _geometric(axial[k], length[k], Gr, gexp, pos, free,
                                                    tip, T, U[k + 1], z, y, sink)
            for j in range(n_terms):
                _term_scale(tk, sh_root_m[k], j, sh_plane, tj)
                _term_scale(sk, sh_root_s[k], j, sh_plane, sj)
                terms[k + 1, 4] += 0.5 * (
                    _quadratic(tj, order, sh_M_band[j], free, tip, T, V[k + 1], z)
                    + _quadratic(sj, order, sh_K_band[j], free, tip, T, U[k + 1], z))
            for j in range(joint_band.shape[0]):
                terms[k + 1, 4] += 0.5 * _quadratic(unit, order, joint_band[j], free, tip, T,
                                                    U[k + 1], z)
        r2 = 0.0
        norms[:] = 0.0
        for i in range(n):
            q = loads[k, i]
            r = MA[i] + CV[i] + KU[i] - q
            r2 += r * r
            norms[0] += MA[i] * MA[i]
            norms[1] += CV[i] * CV[i]
            norms[2] += KU[i] * KU[i]
            norms[3] += q * q
        scale = max(np.sqrt(norms.max()), np.finfo(np.float64).tiny)
        terms[k, 5] = np.sqrt(r2) / scale
    return terms


def integrate_trajectory(asm: SystemAssembler, loads: np.ndarray, dt: float, u0, v0, a0, *,
                         beta: float = 0.25, gamma: float = 0.5, damping: Rayleigh | None = None,
                         progress=None, block: int = 2000) -> NewmarkResult:
    """Newmark-β integration of the KED system of ``asm`` over every instant of its history.

    The same algorithm and arithmetic as :func:`elastokin.solve.newmark.integrate` with
    :meth:`~elastokin.fe.system.SystemAssembler.step` (equal to round-off), compiled as one loop;
    the steps run in blocks of ``block`` so that ``progress`` (called with the last step done)
    can follow a long trajectory.

    Parameters
    ----------
    asm : SystemAssembler
    loads : ndarray (n_t, n_dof)
        Q_q at every instant (:meth:`~elastokin.fe.system.SystemAssembler.loads`).
    dt : float
        Time step, s.
    u0, v0, a0 : array_like (n_dof,)
        Initial state; ``a0`` the initial acceleration (required: the compiled path has no
        default, see :func:`elastokin.solve.newmark.initial_acceleration`).
    beta, gamma : float
        Newmark parameters.
    damping : Rayleigh or None

    Raises
    ------
    SingularConfigurationError
        K̂ is not positive definite at some step.
    """
    arr = asm.kernel_arrays
    n_t, n = loads.shape
    c = np.array([1 / (beta * dt**2), gamma / (beta * dt), 1 / (beta * dt),
                  1 / (2 * beta) - 1, gamma / beta - 1, dt * (gamma / (2 * beta) - 1),
                  dt * (1 - gamma), dt * gamma])
    ray_a, ray_b = (0.0, 0.0) if damping is None else (float(damping.a), float(damping.b))
    c_mass, c_stiffness = c[0] + c[1] * ray_a, 1.0 + c[1] * ray_b
    weights_of_powers = c_stiffness + (c_mass - c_stiffness) * arr.is_mass
    if arr.axial_force.shape[0] > 0:
        # the geometric stiffness is not in the Rayleigh damping (C = a M + b K_e)
        weights_of_powers = np.where(arr.is_geometric > 0, 1.0, weights_of_powers)
    U = np.empty((n_t, n))
    V, A = np.empty_like(U), np.empty_like(U)
    U[0], V[0], A[0] = u0, v0, a0
    loads = np.ascontiguousarray(loads, dtype=float)
    for first in range(0, n_t - 1, block):
        last = min(first + block, n_t - 1)
        step, status = newmark_steps(
            first, last, U, V, A, loads, arr.length_powers, weights_of_powers, arr.stack,
            arr.n_f, arr.w, arr.transfer, arr.platform_mass, arr.t, arr.s, arr.scale_column,
            arr.order, arr.M_band, arr.K_band, arr.free, arr.tip, c, c_mass, ray_a, ray_b,
            arr.shear_M_band, arr.shear_K_band, arr.shear_root_mass, arr.shear_root_stiffness,
            arr.shear_plane, arr.joint_band)
        if status:
            raise SingularConfigurationError(
                f"the system matrix is not positive definite at step {step} (pivot "
                f"{status - 1}): singular configuration")
        if progress is not None:
            progress(last)
    return NewmarkResult(U, V, A)


def energy_balance_trajectory(asm: SystemAssembler, history: NewmarkResult, loads: np.ndarray,
                              damping: Rayleigh | None = None) -> EnergyBalance:
    """:func:`elastokin.solve.newmark.energy_balance` of a history of ``asm``, from one compiled
    pass (:func:`energy_terms`); equal to it to round-off."""
    arr = asm.kernel_arrays
    U, V, A = history.displacement, history.velocity, history.acceleration
    ray_a, ray_b = (0.0, 0.0) if damping is None else (float(damping.a), float(damping.b))
    terms = energy_terms(U, V, A, np.ascontiguousarray(loads, dtype=float), arr.t, arr.s,
                         arr.scale_column, arr.order, arr.M_band, arr.K_band, arr.free,
                         arr.tip, arr.transfer, arr.platform_mass, ray_a, ray_b, arr.axial_force, arr.element_length,
                         arr.Gr, arr.geometric_exponent, arr.element_position,
                         arr.shear_M_band, arr.shear_K_band, arr.shear_root_mass,
                         arr.shear_root_stiffness, arr.shear_plane, arr.joint_band)
    kinetic, strain = terms[:, 0], terms[:, 1]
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
