"""The whole trajectory of a case in compiled code: Newmark-β steps of the KED system, with no
Python per step (its energy balance: :mod:`elastokin.solve.energy_pass`).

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

"""

from __future__ import annotations

import numpy as np

from ..errors import SingularConfigurationError
from ..fe.kernels import arrow_factor_solve, njit, sym_band_matvec
from ..fe.link_kernels import _gather_link, _scatter_link, link_products, tip_blocks_to_arrow
from ..fe.system import SystemAssembler
from .newmark import NewmarkResult, Rayleigh


@njit(cache=True, nogil=True)
def newmark_steps(first, last, U, V, A, loads, offset, length_powers, weights_of_powers, stack,
                  n_f, w, transfer, platform_mass, t, s, scale_column, order, M_band, K_band,
                  free, tip, c, c_mass, ray_a, ray_b, sh_M_band, sh_K_band, sh_root_m,
                  sh_root_s, sh_plane, joint_band):
    """Steps ``first`` … ``last − 1`` → ``first + 1`` … ``last`` of the Newmark integration of
    the KED system, in place in U, V, A, from the state of instant ``first``: row k − ``offset``
    of U, V, A and of the ``loads`` holds instant k (offset 0: whole histories (n_t, n_dof)).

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
    u = U[first - offset].copy()
    v = V[first - offset].copy()
    a = A[first - offset].copy()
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
        rhs = loads[k - offset] + y
        x, status = arrow_factor_solve(head, coupling, band, rhs)
        if status:
            return k, status
        for i in range(n):
            a_new = c[0] * (x[i] - u[i]) - inertia[i]
            v[i] = v[i] + (c[6] * a[i] + c[7] * a_new)
            u[i] = x[i]
            a[i] = a_new
        U[k - offset] = u
        V[k - offset] = v
        A[k - offset] = a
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
def _platform(M0, x, out):
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += M0[i, j] * x[j]
        out[i] += acc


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
    n_t, n = loads.shape
    steps = NewmarkSteps(asm, dt, beta, gamma, damping)
    U = np.empty((n_t, n))
    V, A = np.empty_like(U), np.empty_like(U)
    U[0], V[0], A[0] = u0, v0, a0
    loads = np.ascontiguousarray(loads, dtype=float)
    for first in range(0, n_t - 1, block):
        last = min(first + block, n_t - 1)
        steps.run(first, last, U, V, A, loads, 0)
        if progress is not None:
            progress(last)
    return NewmarkResult(U, V, A)


class NewmarkSteps:
    """The compiled Newmark steps of an assembler (:func:`newmark_steps`) with the constants of
    a time step, Newmark parameters and damping computed once."""

    def __init__(self, asm: SystemAssembler, dt: float, beta: float, gamma: float,
                 damping: Rayleigh | None):
        arr = self.arrays = asm.kernel_arrays
        self.c = np.array([1 / (beta * dt**2), gamma / (beta * dt), 1 / (beta * dt),
                           1 / (2 * beta) - 1, gamma / beta - 1, dt * (gamma / (2 * beta) - 1),
                           dt * (1 - gamma), dt * gamma])
        self.ray_a, self.ray_b = ((0.0, 0.0) if damping is None
                                  else (float(damping.a), float(damping.b)))
        self.c_mass = self.c[0] + self.c[1] * self.ray_a
        c_stiffness = 1.0 + self.c[1] * self.ray_b
        weights = c_stiffness + (self.c_mass - c_stiffness) * arr.is_mass
        if arr.axial_force.shape[0] > 0:
            # the geometric stiffness is not in the Rayleigh damping (C = a M + b K_e)
            weights = np.where(arr.is_geometric > 0, 1.0, weights)
        self.weights_of_powers = weights

    def run(self, first: int, last: int, U, V, A, loads, offset: int) -> None:
        """Instants ``first`` + 1 … ``last`` from ``first``, in place (rows k − ``offset``).

        Raises
        ------
        SingularConfigurationError
            K̂ is not positive definite at some step.
        """
        arr = self.arrays
        step, status = newmark_steps(
            first, last, U, V, A, loads, offset, arr.length_powers, self.weights_of_powers,
            arr.stack, arr.n_f, arr.w, arr.transfer, arr.platform_mass, arr.t, arr.s,
            arr.scale_column, arr.order, arr.M_band, arr.K_band, arr.free, arr.tip, self.c,
            self.c_mass, self.ray_a, self.ray_b, arr.shear_M_band, arr.shear_K_band,
            arr.shear_root_mass, arr.shear_root_stiffness, arr.shear_plane, arr.joint_band)
        if status:
            raise SingularConfigurationError(
                f"the system matrix is not positive definite at step {step} (pivot "
                f"{status - 1}): singular configuration")
