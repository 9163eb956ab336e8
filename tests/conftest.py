"""What several test files check alike.

``compiled_vs_step_by_step``: the whole trajectory in compiled code
(:mod:`elastokin.solve.compiled`) against the step-by-step Newmark path it replaces
(:func:`elastokin.solve.newmark.integrate` with :meth:`SystemAssembler.step`, itself checked
against closed forms in ``test_newmark_sdof.py`` and against OpenSees in ``test_opensees.py``),
and its one-pass energy balance against the vectorised
:func:`elastokin.solve.newmark.energy_balance`, for whatever model options the case has.

``tiny_local``: the tiny study (config/tiny.yaml) run once through the workflow, locally, for
the whole test session: the workflow's own tests read it, and the SLURM test compares its
cluster run with it (each ran it on its own before: a minute more).

``slurm_study``: the same study on a SLURM test cluster of this machine
(``slurm_cluster.py``), started as the session starts when test_slurm.py is among its tests,
so that it runs while the other tests do (it takes minutes, mostly waiting for the executor's
status checks).
"""

import contextlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import slurm_cluster

from elastokin.solve import case as solver
from elastokin.solve.compiled import integrate_trajectory
from elastokin.solve.energy_pass import energy_balance_trajectory
from elastokin.solve.newmark import energy_balance, initial_acceleration, integrate

ROOT = Path(__file__).parents[1]
TINY = ROOT / "config" / "tiny.yaml"
SNAKEMAKE = shutil.which("snakemake", path=f"{Path(sys.executable).parent}{os.pathsep}"
                                          f"{os.environ.get('PATH', '')}")


def snakemake_command(workdir, configfile, *args):
    """``snakemake`` on the repository's workflow in ``workdir`` (-d) for the study file
    ``configfile``, chosen the way that works on a cluster too: one --config key."""
    return [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), "--config",
            f"study={Path(configfile).resolve()}", *args]


def run_snakemake(workdir, configfile, *args, check=True, timeout=600, env=None):
    """Run :func:`snakemake_command`; fail the test if it fails (``check``)."""
    proc = subprocess.run(snakemake_command(workdir, configfile, *args), cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout, check=False, env=env)
    if check and proc.returncode != 0:
        pytest.fail(f"snakemake failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n"
                    f"{proc.stderr[-4000:]}")
    return proc


@pytest.fixture(scope="session")
def tiny_local(tmp_path_factory):
    """(working directory, the completed process) of the tiny study run locally on 2 cores.
    Read it, do not write in it: several test files share it."""
    if SNAKEMAKE is None:
        pytest.skip("snakemake is not installed")
    workdir = tmp_path_factory.mktemp("tiny-local")
    return workdir, run_snakemake(workdir, TINY, "--cores", "2")


# why the SLURM test cannot run here, or None
SLURM_SKIP = "snakemake is not installed" if SNAKEMAKE is None else slurm_cluster.SKIP


@pytest.fixture(scope="session")
def slurm_study(tmp_path_factory):
    """The tiny study running on the SLURM test cluster (a ``slurm_cluster.StudyRun``), or the
    exception that stopped the cluster from starting (test_slurm.py fails on it; the other tests
    go on)."""
    if SLURM_SKIP is not None:
        pytest.skip(SLURM_SKIP)
    with contextlib.ExitStack() as stack:
        try:
            cluster = stack.enter_context(slurm_cluster.running_cluster())
            workdir = tmp_path_factory.mktemp("tiny-slurm")
            run = slurm_cluster.StudyRun(cluster, workdir, snakemake_command(
                workdir, TINY, *slurm_cluster.slurm_args()))
            stack.callback(run.stop)
        except (slurm_cluster.ClusterError, OSError, subprocess.SubprocessError) as exc:
            run = exc
        yield run


@pytest.fixture(scope="session", autouse=True)
def _slurm_study_first(request):
    """Start ``slurm_study`` before the session's first test, if test_slurm.py will ask for it."""
    if SLURM_SKIP is None and any(item.path.name == "test_slurm.py"
                                  for item in request.session.items):
        request.getfixturevalue("slurm_study")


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
