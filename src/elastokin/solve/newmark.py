"""Newmark-β time integration of M(t) ü + C(t) u̇ + K(t) u = Q(t).

Independent of the mechanism: the system is a callable that returns, at each step, either the
matrices and the load ``(M, C, K, Q)`` (dense arrays or :class:`~elastokin.fe.arrow.ArrowMatrix`)
or an object of the :class:`StepSystem` protocol, which lets a structured system combine and
apply its matrices without forming them. Either way the time-varying coefficients (the KED
"instantaneous structure") are re-evaluated at every step.

Book notation (Bathe, *Finite Element Procedures*, §9.2.4): with step ``dt`` and parameters
``beta``, ``gamma``,

    a_0 = 1/(β dt²), a_1 = γ/(β dt), a_2 = 1/(β dt), a_3 = 1/(2β) − 1, a_4 = γ/β − 1,
    a_5 = dt (γ/(2β) − 1),
    K̂ = K + a_1 C + a_0 M,
    Q̂ = Q_{n+1} + M (a_0 u_n + a_2 u̇_n + a_3 ü_n) + C (a_1 u_n + a_4 u̇_n + a_5 ü_n),
    u_{n+1} = K̂⁻¹ Q̂, ü_{n+1} = a_0 (u_{n+1} − u_n) − a_2 u̇_n − a_3 ü_n,
    u̇_{n+1} = u̇_n + dt ((1 − γ) ü_n + γ ü_{n+1}).

γ = 1/2, β = 1/4 (average acceleration) is second-order accurate, unconditionally stable and
conserves the energy of an undamped, unforced constant system.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..fe.arrow import solve


@dataclass(frozen=True)
class Rayleigh:
    """Rayleigh damping C = a M + b K: ``a`` in 1/s, ``b`` in s."""

    a: float
    b: float


class StepSystem(Protocol):
    """The system at one step, as the integrator needs it."""

    load: np.ndarray

    def effective(self, c_mass: float, c_damping: float, c_stiffness: float):
        """c_mass M + c_damping C + c_stiffness K, as something :func:`~elastokin.fe.arrow.solve`
        accepts."""

    def apply(self, x_mass, x_damping, x_stiffness) -> np.ndarray:
        """M x_mass + C x_damping + K x_stiffness (a ``None`` vector contributes nothing)."""


class MatrixStep:
    """:class:`StepSystem` of explicit matrices; C may be None, a matrix or :class:`Rayleigh`."""

    def __init__(self, M, C, K, Q):
        self.M, self.C, self.K, self.load = M, C, K, Q

    def effective(self, c_mass, c_damping, c_stiffness):
        C = self.C
        if isinstance(C, Rayleigh):
            return (c_stiffness + c_damping * C.b) * self.K + (c_mass + c_damping * C.a) * self.M
        A = c_stiffness * self.K + c_mass * self.M
        return A if C is None or c_damping == 0 else A + c_damping * C

    def apply(self, x_mass, x_damping, x_stiffness):
        C = self.C
        xm = np.zeros_like(self.load) if x_mass is None else x_mass
        xk = np.zeros_like(self.load) if x_stiffness is None else x_stiffness
        if x_damping is not None and isinstance(C, Rayleigh):
            xm, xk = xm + C.a * x_damping, xk + C.b * x_damping
        y = self.M @ xm + self.K @ xk
        if x_damping is not None and C is not None and not isinstance(C, Rayleigh):
            y = y + C @ x_damping
        return y


#: ``system(k)`` at step k (time k·dt): ``(M, C, K, Q)`` or a :class:`StepSystem`.
SystemAtStep = Callable[[int], "tuple | StepSystem"]


def _step(system: SystemAtStep, k: int) -> StepSystem:
    s = system(k)
    return MatrixStep(*s) if isinstance(s, tuple) else s


@dataclass(frozen=True)
class EnergyBalance:
    """Energy bookkeeping of an integration, each of shape (n_steps + 1,), J.

    ``kinetic`` ½ u̇ᵀMu̇ and ``strain`` ½ uᵀKu at each step; cumulative ``external_work`` of Q,
    ``dissipated`` by C and ``parametric_work`` done by the change of M and K between steps (the
    instantaneous structure changes under a frozen state). ``residual`` = ΔE − (W_ext − W_diss +
    W_par) is zero for exact integration and zero to round-off for average acceleration on a
    constant system; ``equation_residual`` is ‖M ü + C u̇ + K u − Q‖ over the largest of the four terms' norms.
    """

    kinetic: np.ndarray
    strain: np.ndarray
    external_work: np.ndarray
    dissipated: np.ndarray
    parametric_work: np.ndarray
    residual: np.ndarray
    equation_residual: np.ndarray


@dataclass(frozen=True)
class NewmarkResult:
    """Histories of shape (n_steps + 1, n_dof): displacement, velocity, acceleration."""

    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


def initial_acceleration(step: StepSystem, u0, v0) -> np.ndarray:
    """ü_0 = M⁻¹ (Q − C u̇_0 − K u_0), the acceleration consistent with the initial state."""
    return solve(step.effective(1.0, 0.0, 0.0), step.load - step.apply(None, v0, u0))


def integrate(system: SystemAtStep, n_steps: int, dt: float, u0, v0, *, beta: float = 0.25,
              gamma: float = 0.5, a0_initial=None,
              progress: Callable[[int], None] | None = None) -> NewmarkResult:
    """Integrate ``n_steps`` steps of size ``dt`` (s) from displacement ``u0`` and velocity ``v0``.

    Parameters
    ----------
    system : callable
        ``system(k)`` returns ``(M, C, K, Q)`` or a :class:`StepSystem` at time ``k * dt``.
    n_steps : int
    dt : float
        Time step, s.
    u0, v0 : array_like
        Initial state.
    beta, gamma : float
        Newmark parameters.
    a0_initial : array_like, optional
        Initial acceleration; by default the one consistent with the equation at t = 0.
    progress : callable, optional
        Called with the number of the step just completed.

    Returns
    -------
    NewmarkResult
    """
    u = np.array(u0, dtype=float)
    v = np.array(v0, dtype=float)
    step = _step(system, 0)
    a = initial_acceleration(step, u, v) if a0_initial is None else np.array(a0_initial, float)
    c0, c1, c2 = 1 / (beta * dt**2), gamma / (beta * dt), 1 / (beta * dt)
    c3, c4, c5 = 1 / (2 * beta) - 1, gamma / beta - 1, dt * (gamma / (2 * beta) - 1)

    U = np.empty((n_steps + 1, u.size))
    V, A = np.empty_like(U), np.empty_like(U)
    U[0], V[0], A[0] = u, v, a
    dt_old, dt_new = dt * (1 - gamma), dt * gamma
    for k in range(1, n_steps + 1):
        step = _step(system, k)
        inertia = c2 * v + c3 * a                     # a_2 u̇_n + a_3 ü_n
        rhs = step.load + step.apply(c0 * u + inertia, c1 * u + c4 * v + c5 * a, None)
        u_new = solve(step.effective(c0, c1, 1.0), rhs)
        a_new = c0 * (u_new - u) - inertia
        v = v + (dt_old * a + dt_new * a_new)
        u, a = u_new, a_new
        U[k], V[k], A[k] = u, v, a
        if progress is not None:
            progress(k)
    return NewmarkResult(U, V, A)


def energy_balance(result: NewmarkResult, load: np.ndarray, mass_product: Callable,
                   stiffness_product: Callable, damping=None) -> EnergyBalance:
    """The energy balance of an integrated history, vectorised over the steps.

    Parameters
    ----------
    result : NewmarkResult
    load : ndarray (n_steps + 1, n_dof)
        Q at every step.
    mass_product, stiffness_product : callable
        ``f(X)`` → the rows ``M_k X[k]`` (resp. ``K_k X[k]``) for X of shape (n_steps + 1, n_dof).
    damping : None, Rayleigh or callable
        C = 0, C = a M + b K, or ``f(X)`` → ``C_k X[k]``.

    Notes
    -----
    Works are trapezoidal sums over the steps, ΔW = Δuᵀ (F_k + F_{k+1}) / 2; the parametric work
    of a step is the change of ½ u̇ᵀMu̇ + ½ uᵀKu when the matrices change under a frozen state,
    averaged over the states at both ends of the step (second order in the step).
    """
    U, V, A = result.displacement, result.velocity, result.acceleration
    n = len(U)
    previous = np.concatenate([[0], np.arange(n - 1)])
    following = np.concatenate([np.arange(1, n), [n - 1]])
    MV, MA, MVp, MVn = (mass_product(X) for X in (V, A, V[previous], V[following]))
    KU, KUp, KUn = (stiffness_product(X) for X in (U, U[previous], U[following]))
    if isinstance(damping, Rayleigh):
        CV = damping.a * MV + damping.b * stiffness_product(V)
    elif damping is None:
        CV = np.zeros_like(V)
    else:
        CV = damping(V)
    dot = lambda X, Y: np.einsum("ti,ti->t", X, Y)
    kinetic, strain = 0.5 * dot(V, MV), 0.5 * dot(U, KU)
    dU = np.diff(U, axis=0)
    trapezoid = lambda F: np.concatenate([[0.0], np.cumsum(dot(dU, (F[1:] + F[:-1]) / 2))])
    external, dissipated = trapezoid(load), trapezoid(CV)
    energy = kinetic + strain
    # step k-1 → k, midpoint in the state: the old state seen by the new matrices and the new
    # state seen by the old ones (the rows of MVn, KUn hold M_j V[j+1], K_j U[j+1])
    old_state_new_matrices = 0.5 * dot(V[previous], MVp) + 0.5 * dot(U[previous], KUp)
    new_state_old_matrices = 0.5 * dot(V, MVn[previous]) + 0.5 * dot(U, KUn[previous])
    step_work = 0.5 * ((old_state_new_matrices - energy[previous])
                       + (energy - new_state_old_matrices))
    step_work[0] = 0.0
    parametric = np.cumsum(step_work)
    residual = energy - energy[0] - (external - dissipated + parametric)
    r = MA + CV + KU - load
    terms = np.max([np.linalg.norm(X, axis=1) for X in (MA, CV, KU, load)], axis=0)
    equation = np.linalg.norm(r, axis=1) / np.maximum(terms, np.finfo(float).tiny)
    return EnergyBalance(kinetic, strain, external, dissipated, parametric, residual, equation)
