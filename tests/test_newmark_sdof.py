"""Newmark-β against exact solutions of a single-DOF oscillator m ẍ + c ẋ + k x = F(t).

Truth: the closed-form responses of the linear oscillator (e.g. Chopra, *Dynamics of
Structures*, §2.1–2.2, §3.1, §4.3). Average acceleration (γ = 1/2, β = 1/4) is second-order
accurate, so halving the step divides the error by about 4.
"""

import numpy as np
import pytest

from elastokin.fe.arrow import ArrowMatrix
from elastokin.solve.newmark import energy_balance, integrate

m, k = 2.0, 800.0                      # kg, N/m → ω = 20 rad/s
w = np.sqrt(k / m)
T_END = 1.0


def sdof(c=0.0, force=lambda t: 0.0, dt=1e-3):
    def system(step):
        M, K = np.array([[m]]), np.array([[k]])
        return M, (np.array([[c]]) if c else None), K, np.array([force(step * dt)])
    return system


def run(system, dt, x0, v0):
    n = round(T_END / dt)
    res = integrate(system, n, dt, [x0], [v0])
    return dt * np.arange(n + 1), res.displacement[:, 0]


def exact_free(t, x0, v0, zeta):
    wd = w * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * w * t) * (x0 * np.cos(wd * t) + (v0 + zeta * w * x0) / wd * np.sin(wd * t))


CASES = {
    # name: (c, force, x0, v0, exact(t))
    "undamped free": (0.0, lambda t: 0.0, 0.01, 0.3, lambda t: exact_free(t, 0.01, 0.3, 0.0)),
    "damped free": (2 * 0.05 * m * w, lambda t: 0.0, 0.01, 0.3,
                    lambda t: exact_free(t, 0.01, 0.3, 0.05)),
    # step load F on a damped oscillator at rest: x = F/k [1 − e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t)]
    "damped step load": (2 * 0.05 * m * w, lambda t: 10.0, 0.0, 0.0,
                         lambda t: 10.0 / k * (1 - exact_free(t, 1.0, 0.0, 0.05))),
    # harmonic load F0 sin Ωt on an undamped oscillator at rest:
    # x = F0 / (k (1 − r²)) (sin Ωt − r sin ωt), r = Ω/ω
    "undamped harmonic load": (0.0, lambda t: 5.0 * np.sin(7.0 * t), 0.0, 0.0,
                               lambda t: 5.0 / (k * (1 - (7.0 / w) ** 2))
                               * (np.sin(7.0 * t) - 7.0 / w * np.sin(w * t))),
}


@pytest.mark.parametrize("name", CASES)
def test_sdof_matches_exact_solution(name):
    c, force, x0, v0, exact = CASES[name]
    dt = 2.5e-4                                    # 1257 steps per period
    t, x = run(sdof(c, force, dt), dt, x0, v0)
    scale = np.abs(exact(t)).max()
    # period error of average acceleration ≈ (ω dt)²/12 = 2e-6 per radian; over 20 rad of
    # phase that is ≈ 5e-5 of the amplitude, so 2e-4 catches any first-order error
    assert np.abs(x - exact(t)).max() < 2e-4 * scale


@pytest.mark.parametrize("name", CASES)
def test_sdof_observed_order_is_two(name):
    c, force, x0, v0, exact = CASES[name]
    steps = np.array([4e-3, 2e-3, 1e-3, 5e-4])
    errors = []
    for dt in steps:
        t, x = run(sdof(c, force, dt), dt, x0, v0)
        errors.append(np.abs(x - exact(t)).max())
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert 1.9 < order < 2.1, (order, errors)


def test_energy_is_conserved_for_undamped_unforced_system():
    # average acceleration conserves ½ vᵀMv + ½ uᵀKu exactly for a constant linear system
    rng = np.random.default_rng(1)
    X = rng.normal(size=(5, 5))
    M = X @ X.T + 5 * np.eye(5)
    Y = rng.normal(size=(5, 5))
    K = 100 * (Y @ Y.T + np.eye(5))
    u0, v0 = rng.normal(size=5), rng.normal(size=5)
    res = integrate(lambda s: (M, None, K, np.zeros(5)), 2000, 1e-2, u0, v0)
    energy = 0.5 * np.einsum("ti,ij,tj->t", res.velocity, M, res.velocity) + \
        0.5 * np.einsum("ti,ij,tj->t", res.displacement, K, res.displacement)
    assert np.abs(energy / energy[0] - 1).max() < 1e-11


def _random_arrow(rng, n_bodies=3, n=4, h=6):
    X = rng.normal(size=(h + n_bodies * n,) * 2)
    A = X @ X.T + (h + n_bodies * n) * np.eye(h + n_bodies * n)
    for i in range(n_bodies):               # cut body-body coupling: an arrow matrix
        for j in range(n_bodies):
            if i != j:
                A[h + i * n:h + (i + 1) * n, h + j * n:h + (j + 1) * n] = 0
    head = A[:h, :h]
    coupling = np.stack([A[h + i * n:h + (i + 1) * n, :h] for i in range(n_bodies)])
    body = np.stack([A[h + i * n:h + (i + 1) * n, h + i * n:h + (i + 1) * n]
                     for i in range(n_bodies)])
    return A, ArrowMatrix(head, coupling, body)


def test_arrow_matrix_agrees_with_dense_algebra():
    rng = np.random.default_rng(2)
    A, arrow = _random_arrow(rng)
    x = rng.normal(size=A.shape[0])
    np.testing.assert_allclose(arrow.to_dense(), A, rtol=0, atol=0)
    np.testing.assert_allclose(arrow @ x, A @ x, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(arrow.solve(x), np.linalg.solve(A, x), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose((2.0 * arrow + arrow).to_dense(), 3 * A, rtol=1e-15)


def test_newmark_on_arrow_matrices_equals_dense():
    rng = np.random.default_rng(3)
    A, arrow_K = _random_arrow(rng)
    _, arrow_M = _random_arrow(rng)
    M = arrow_M.to_dense()
    n = A.shape[0]
    f = rng.normal(size=n)
    dense = integrate(lambda s: (M, 0.01 * A, A, f), 50, 1e-2, np.zeros(n), np.zeros(n))
    arrow = integrate(lambda s: (arrow_M, 0.01 * arrow_K, arrow_K, f), 50, 1e-2,
                      np.zeros(n), np.zeros(n))
    np.testing.assert_allclose(arrow.displacement, dense.displacement, rtol=1e-9, atol=1e-13)


def test_rayleigh_damping_equals_explicit_damping_matrix():
    from elastokin.solve.newmark import Rayleigh

    rng = np.random.default_rng(4)
    X = rng.normal(size=(4, 4))
    M, K = X @ X.T + 4 * np.eye(4), 50 * np.eye(4) + X.T @ X
    f = rng.normal(size=4)
    a, b = 0.3, 2e-3
    explicit = integrate(lambda s: (M, a * M + b * K, K, f), 200, 1e-2, np.zeros(4), np.ones(4))
    folded = integrate(lambda s: (M, Rayleigh(a, b), K, f), 200, 1e-2, np.zeros(4), np.ones(4))
    np.testing.assert_allclose(folded.displacement, explicit.displacement, rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(folded.acceleration, explicit.acceleration, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", CASES)
def test_energy_balance_closes_for_constant_systems(name):
    # average acceleration satisfies the discrete energy balance exactly for constant M, C, K
    # (Hughes, The Finite Element Method, §9.3), with trapezoidal work of Q and of C u̇
    c, force, x0, v0, _ = CASES[name]
    res = integrate(sdof(c, force, 1e-3), 1000, 1e-3, [x0], [v0])
    Q = np.array([[force(i * 1e-3)] for i in range(1001)])
    b = energy_balance(res, Q, lambda X: m * X, lambda X: k * X, lambda X: c * X)
    scale = np.abs(np.concatenate([b.kinetic + b.strain, b.external_work, b.dissipated])).max()
    assert np.abs(b.residual).max() < 1e-12 * scale
    assert np.abs(b.parametric_work).max() < 1e-14 * scale
    assert b.dissipated[-1] >= 0 and (c == 0) == (b.dissipated[-1] == 0)
    # ü_{n+1} = a_0 (u_{n+1} − u_n) − … amplifies round-off by about 1/(ω dt)² = 2500
    assert b.equation_residual.max() < 1e-9


def test_parametric_work_of_a_stiffening_spring():
    # a spring stiffened while its mass is held still gains ½ ΔK u² of strain energy, all of it
    # parametric work; the balance still closes to second order in the step
    k_of_t = lambda t: k * (1 + t)
    system = lambda s: (np.array([[m]]), None, np.array([[k_of_t(s * 1e-4)]]), np.zeros(1))
    res = integrate(system, 10000, 1e-4, [0.01], [0.0])
    stiffness = k_of_t(1e-4 * np.arange(10001))[:, None]
    b = energy_balance(res, np.zeros((10001, 1)), lambda X: m * X, lambda X: stiffness * X)
    energy = b.kinetic + b.strain
    assert energy[-1] > 1.2 * energy[0]                   # stiffening pumps energy in
    assert np.abs(b.residual).max() < 1e-4 * energy.max()
    assert b.parametric_work[-1] > 0.2 * energy[0]
