"""The whole trajectory in compiled code against the step-by-step path it replaces.

Truth: :func:`elastokin.solve.newmark.integrate` with :meth:`SystemAssembler.step` (itself
checked against closed forms in ``test_newmark_sdof.py`` and against OpenSees in
``test_opensees.py``) and the vectorised :func:`elastokin.solve.newmark.energy_balance`: the
compiled loop must reproduce them to round-off, for both elements, damped and undamped, from the
quasi-static state and from rest.
"""

import numpy as np
import pytest

import elastokin
from elastokin.solve import case as solver
from elastokin.solve.compiled import energy_balance_trajectory, integrate_trajectory
from elastokin.solve.newmark import Rayleigh, energy_balance, initial_acceleration, integrate

REFERENCE = "config/reference.yaml"
#: Compliant joints (docs/model.md §4.7): the springs enter every product and the energies.
JOINTS = ("model.joint_stiffness.clamp_translation=1e8", "model.joint_stiffness.clamp_rotation=1e5",
          "model.joint_stiffness.spherical_translation=2e8")


def _system(overrides):
    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.04", *overrides])
    integ = case.integration
    n_steps = integ.n_steps(case.trajectory.duration)
    time = integ.time_step * np.arange(n_steps + 1)
    poses = solver.nominal_motion(case, time)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    return case, asm, n_steps, asm.loads()


# energy_rtol: the tolerance of the energies against the largest kinetic + strain energy. The
# parametric work sums differences of quadratic forms of nearly equal states; the spherical
# spring's form k (ζ_tip² + ζ_joint² − 2 ζ_tip ζ_joint) cancels large terms to a small energy
# (measured: 1.7e-12 with the springs below against 1.7e-13 rigid), so its round-off is larger.
@pytest.mark.parametrize("overrides, damped, energy_rtol", [
    ((), True, 1e-12),
    (("discretization.element=hermite3",), True, 1e-12),
    (("integration.initial_state=rest",), False, 1e-12),
    (("discretization.elements_per_link=3", "integration.beta=0.3025",
      "integration.gamma=0.6"), True, 1e-12),
    (JOINTS, True, 1e-11),
    (("discretization.element=hermite3", "model.shear_deformation=true", *JOINTS), True, 1e-11),
])
def test_compiled_trajectory_equals_the_step_by_step_path(overrides, damped, energy_rtol):
    case, asm, n_steps, loads = _system(overrides)
    integ = case.integration
    damping = Rayleigh(3.0, 2e-5) if damped else None
    if integ.initial_state == "static":
        u0, v0, a0 = solver.quasi_static_start(case, asm.n_dof)
    else:
        u0 = v0 = np.zeros(asm.n_dof)
        a0 = initial_acceleration(asm.step(0, damping, loads[0]), u0, v0)
    steps = []
    reference = integrate(lambda k: asm.step(k, damping, loads[k]), n_steps, integ.time_step,
                          u0, v0, a0_initial=a0, beta=integ.beta, gamma=integ.gamma)
    compiled = integrate_trajectory(asm, loads, integ.time_step, u0, v0, a0, beta=integ.beta,
                                    gamma=integ.gamma, damping=damping, block=7,
                                    progress=steps.append)
    assert steps[-1] == n_steps and steps == sorted(steps)      # progress in blocks of 7
    for name in ("displacement", "velocity", "acceleration"):
        x, y = getattr(reference, name), getattr(compiled, name)
        assert np.abs(x - y).max() <= 1e-12 * np.abs(x).max(), name

    every = np.arange(n_steps + 1)
    expected = energy_balance(reference, loads, lambda X: asm.product("M", X, every),
                              lambda X: asm.product("K", X, every), damping)
    got = energy_balance_trajectory(asm, reference, loads, damping)
    scale = np.abs(expected.kinetic + expected.strain).max()
    for name in ("kinetic", "strain", "external_work", "dissipated", "parametric_work",
                 "residual"):
        assert np.abs(getattr(got, name) - getattr(expected, name)).max() <= energy_rtol * scale, \
            name
    # the equation residual is itself round-off (~1e-12): compare it on the scale of 1
    assert np.abs(got.equation_residual - expected.equation_residual).max() <= 1e-13
