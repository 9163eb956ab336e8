"""What several test files check alike.

``compiled_vs_step_by_step``: the whole trajectory in compiled code
(:mod:`elastokin.solve.compiled`) against the step-by-step Newmark path it replaces
(:func:`elastokin.solve.newmark.integrate` with :meth:`SystemAssembler.step`, itself checked
against closed forms in ``test_newmark_sdof.py`` and against OpenSees in ``test_opensees.py``),
and its one-pass energy balance against the vectorised
:func:`elastokin.solve.newmark.energy_balance`, for whatever model options the case has.
"""

import numpy as np
import pytest

from elastokin.solve import case as solver
from elastokin.solve.compiled import integrate_trajectory
from elastokin.solve.energy_pass import energy_balance_trajectory
from elastokin.solve.newmark import energy_balance, initial_acceleration, integrate

ENERGIES = ("kinetic", "strain", "external_work", "dissipated", "parametric_work", "residual")


def _compiled_vs_step_by_step(case, asm, damping, energy_rtol=1e-12, block=2000):
    """Integrate the trajectory of ``case`` on ``asm`` both ways, from the case's initial state,
    and assert that they agree: the histories to 1e-12 of their largest value (the two paths
    add the same products in the same order), the energies to ``energy_rtol`` of the largest
    kinetic + strain energy and the equation residuals to 1e-13. Returns (compiled history,
    the steps its ``progress`` reported, compiled energy balance)."""
    integ = case.integration
    n_steps = integ.n_steps(case.trajectory.duration)
    loads = asm.loads()
    if integ.initial_state == "static":
        u0, v0, a0 = solver.quasi_static_start(case, asm.n_dof)
    else:
        u0 = v0 = np.zeros(asm.n_dof)
        a0 = initial_acceleration(asm.step(0, damping, loads[0]), u0, v0)
    steps = []
    reference = integrate(lambda k: asm.step(k, damping, loads[k]), n_steps, integ.time_step,
                          u0, v0, a0_initial=a0, beta=integ.beta, gamma=integ.gamma)
    compiled = integrate_trajectory(asm, loads, integ.time_step, u0, v0, a0, beta=integ.beta,
                                    gamma=integ.gamma, damping=damping, block=block,
                                    progress=steps.append)
    for name in ("displacement", "velocity", "acceleration"):
        x, y = getattr(reference, name), getattr(compiled, name)
        assert np.abs(x - y).max() <= 1e-12 * np.abs(x).max(), name

    every = np.arange(n_steps + 1)
    K = lambda X: asm.product("K", X, every)
    # the integrator's damping is of the elastic stiffness, C = a M + b K_e (K = K_e + K_G)
    C = None if damping is None else (
        lambda X: damping.a * asm.product("M", X, every)
        + damping.b * (K(X) - asm.geometric_product(X, every)))
    expected = energy_balance(reference, loads, lambda X: asm.product("M", X, every), K, C)
    got = energy_balance_trajectory(asm, reference, loads, damping)
    scale = np.abs(expected.kinetic + expected.strain).max()
    for name in ENERGIES:
        assert np.abs(getattr(got, name) - getattr(expected, name)).max() <= energy_rtol * scale, \
            name
    # the equation residual is itself round-off (~1e-12): compare it on the scale of 1
    assert np.abs(got.equation_residual - expected.equation_residual).max() <= 1e-13
    return compiled, steps, got


@pytest.fixture
def compiled_vs_step_by_step():
    """:func:`_compiled_vs_step_by_step` (see the module notes)."""
    return _compiled_vs_step_by_step
