"""The whole trajectory in compiled code against the step-by-step path it replaces.

Truth: :func:`elastokin.solve.newmark.integrate` with :meth:`SystemAssembler.step` (itself
checked against closed forms in ``test_newmark_sdof.py`` and against OpenSees in
``test_opensees.py``) and the vectorised :func:`elastokin.solve.newmark.energy_balance`: the
compiled loop must reproduce them to round-off (``compiled_vs_step_by_step`` of
``conftest.py``), for both elements, damped and undamped, from the quasi-static state and from
rest, and with the model options.
"""

import time

import numpy as np
import pytest

import elastokin
from elastokin.solve import case as solver
from elastokin.solve.newmark import Rayleigh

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
    return case, solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])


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
def test_compiled_trajectory_equals_the_step_by_step_path(overrides, damped, energy_rtol,
                                                         compiled_vs_step_by_step):
    case, asm = _system(overrides)
    damping = Rayleigh(3.0, 2e-5) if damped else None
    _, steps, _ = compiled_vs_step_by_step(case, asm, damping, energy_rtol, block=7)
    n_steps = case.integration.n_steps(case.trajectory.duration)
    assert steps[-1] == n_steps and steps == sorted(steps)      # progress in blocks of 7


@pytest.mark.parametrize("overrides", [
    (), ("model.geometric_stiffness=true",),
    ("discretization.element=hermite3", "model.shear_deformation=true", *JOINTS)])
@pytest.mark.parametrize("block", [1, 7, 10000])
@pytest.mark.parametrize("threads", [1, 2])
def test_the_path_marched_in_blocks_equals_the_whole_history_passes(overrides, block, threads):
    # the same kernels in the same order on a sliding window of states: the same numbers as
    # integrate_trajectory + energy_balance_trajectory + stress_history on whole histories
    # (themselves checked against the step-by-step path above), to the last bit; with two
    # threads the blocks are reduced on the second one, from two windows in turn
    from elastokin.solve.compiled import integrate_trajectory
    from elastokin.solve.energy_pass import energy_balance_trajectory
    from elastokin.solve.marching import march
    from elastokin.solve.stress import stress_history

    case, asm = _system(overrides)
    damping = Rayleigh(3.0, 2e-5)
    integ = case.integration
    u0, v0, a0 = solver.quasi_static_start(case, asm.n_dof)
    loads = asm.loads()
    whole = integrate_trajectory(asm, loads, integ.time_step, u0, v0, a0, beta=integ.beta,
                                 gamma=integ.gamma, damping=damping)
    balance = energy_balance_trajectory(asm, whole, loads, damping)
    n_t = loads.shape[0]
    moduli = {"E": 2.1e11, "G": 8e10, "r": 0.02}
    sigma, least = stress_history(asm, whole.displacement, np.arange(n_t), **moduli)
    done = []
    path = march(asm, integ.time_step, u0, v0, a0, beta=integ.beta, gamma=integ.gamma,
                 damping=damping, keep=[0, 5, n_t - 1], progress=done.append, block=block,
                 threads=threads, **moduli)
    for got, want in ((path.platform.displacement, whole.displacement),
                      (path.platform.velocity, whole.velocity),
                      (path.platform.acceleration, whole.acceleration)):
        np.testing.assert_array_equal(got, want[:, :6])
    for name in ("kinetic", "strain", "external_work", "dissipated", "parametric_work",
                 "residual", "equation_residual"):
        np.testing.assert_array_equal(getattr(path.balance, name), getattr(balance, name))
    np.testing.assert_array_equal(path.equivalent_stress, sigma)
    np.testing.assert_array_equal(path.least_axial_strain, least)
    np.testing.assert_array_equal(path.kept_steps, [0, 5, n_t - 1])
    np.testing.assert_array_equal(path.kept_states, whole.displacement[[0, 5, n_t - 1]])
    assert done[-1] == n_t - 1 and done == sorted(done)


@pytest.mark.parametrize("where", ["integration", "reduction"])
def test_a_failure_in_either_thread_of_the_march_is_raised_and_stops_the_other(
        monkeypatch, where):
    # a singular step on the main thread, or a failing reduction on the second: the march
    # raises that error and leaves no thread behind
    import threading

    from elastokin.errors import SingularConfigurationError
    from elastokin.solve import marching

    case, asm = _system(())
    integ = case.integration
    u0, v0, a0 = solver.quasi_static_start(case, asm.n_dof)
    calls = []

    def failing(original):
        def wrapped(*args, **kwargs):
            calls.append(1)
            if len(calls) == 3:
                raise SingularConfigurationError("the system matrix is not positive definite")
            return original(*args, **kwargs)
        return wrapped

    if where == "integration":
        monkeypatch.setattr(marching.NewmarkSteps, "run", failing(marching.NewmarkSteps.run))
    else:
        monkeypatch.setattr(marching, "stress_history", failing(marching.stress_history))
    before = threading.active_count()
    with pytest.raises(SingularConfigurationError, match="not positive definite"):
        marching.march(asm, integ.time_step, u0, v0, a0, beta=integ.beta, gamma=integ.gamma,
                       damping=None, E=2.1e11, G=8e10, r=0.02, block=2, threads=2)
    # the integration stops at its third block; a reduction fails on the second thread and is
    # seen by the main one at its next wait, by when the next block's reduction may have started
    assert len(calls) == 3 if where == "integration" else len(calls) >= 3
    assert threading.active_count() == before
    done = len(calls)
    time.sleep(0.05)
    assert len(calls) == done                # nothing of the march runs after it raised


def test_the_march_refuses_a_pool_of_more_than_one_worker():
    from concurrent.futures import ThreadPoolExecutor

    from elastokin.solve import marching

    _, asm = _system(())
    with ThreadPoolExecutor(max_workers=2) as pool, pytest.raises(
            ValueError, match="pool: expected an executor of one worker"):
        marching.march(asm, 1e-4, np.zeros(asm.n_dof), np.zeros(asm.n_dof),
                       np.zeros(asm.n_dof), beta=0.25, gamma=0.5, damping=None, E=2.1e11,
                       G=8e10, r=0.02, pool=pool)


@pytest.mark.parametrize("threads", [1, 2])
def test_a_case_outside_the_workspace_is_refused_alike_on_one_thread_and_on_two(threads):
    # the workspace check runs beside the structure on two threads: the same refusal first
    from elastokin.errors import WorkspaceError

    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.02",
                                           "mechanism.max_length=0.95"])
    with pytest.raises(WorkspaceError, match=r"^limb 1 at t = 0\.000 s: length .* outside"):
        solver.simulate(case, threads=threads)


def test_simulate_gives_the_same_result_on_one_thread_and_on_two():
    # the modes, the rigid-body forces and the blocks' reductions beside the integration
    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.5"])
    one, two = solver.simulate(case, threads=1), solver.simulate(case, threads=2)
    for name in ("displacement_error", "equivalent_stress", "natural_frequency",
                 "actuator_force", "constraint_force", "condition_number"):
        np.testing.assert_array_equal(getattr(two, name), getattr(one, name), err_msg=name)
    for name in ("kinetic", "strain", "residual"):
        np.testing.assert_array_equal(getattr(two.balance, name), getattr(one.balance, name))
