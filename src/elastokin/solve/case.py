"""One KED case end to end: kinematics → instantaneous structures → Newmark → stress and modes.

:func:`simulate` takes a validated :class:`~elastokin.model.config.Case` and returns a
:class:`CaseResult` (plain arrays, kept apart from the model); :mod:`elastokin.solve.dataset` turns it
into a self-describing xarray dataset.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..fe.arrow import solve
from ..fe.assembly import link_model, structure_history
from ..fe.elements import BeamProperties
from ..fe.recovery import station_deflection
from ..fe.system import SystemAssembler
from ..io.log import phase
from ..model import kinematics
from ..model.config import Case
from ..model.materials import Material, Section
from ..model.motion import case_kinematics, limb_kinematics, nominal_motion, workspace_report
from ..model.spatial import cross
from .marching import beside, march
from .modal import UncoupledBlocks, natural_frequencies
from .newmark import EnergyBalance, Rayleigh, initial_acceleration
from .ranges import check_finite_results, check_range


@dataclass(frozen=True, eq=False)
class CaseResult:
    """Everything one case computes. Shapes: n_t instants, n_l limbs, n_s stations."""

    time: np.ndarray                   # (n_t,) s
    platform_position: np.ndarray      # (n_t, 3) nominal B, m
    displacement_error: np.ndarray     # (n_t, 6) h_0 = (Δp m, Δθ rad)
    velocity_error: np.ndarray         # (n_t, 6)
    acceleration_error: np.ndarray     # (n_t, 6)
    limb_length: np.ndarray            # (n_t, n_l) m
    exposed_length: np.ndarray         # (n_t, n_l) m
    condition_number: np.ndarray       # (n_t,)
    actuator_force: np.ndarray         # (n_t, n_l) N, rigid platform inverse dynamics
    constraint_force: np.ndarray       # (n_t, n_revolute) N, along the revolute axes
    station_fraction: np.ndarray       # (n_s,)
    equivalent_stress: np.ndarray      # (n_t, n_l, n_s) Pa
    buckling_ratio: np.ndarray         # (n_t, n_l) largest compression / Euler load of the link
    warnings: tuple[str, ...]          # where the linear KED model is outside its assumptions
    modal_time: np.ndarray             # (n_m,) s
    natural_frequency: np.ndarray      # (n_m, n_modes) Hz
    balance: EnergyBalance             # energy bookkeeping and equation residual per step
    rayleigh: tuple[float, float]      # (a 1/s, b s): C = a M + b K
    damping_frequencies: tuple[float, float]   # Hz, where the damping ratios hold
    n_dof: int
    centre_lines: dict | None = None   # output.centre_line_every: the links' deflected lines


def beam_properties(material: Material, section: Section) -> BeamProperties:
    """The properties of a uniform beam of ``material`` with cross-section ``section``."""
    return BeamProperties(
        E=material.youngs_modulus,
        G=material.shear_modulus,
        rho=material.density,
        A=section.area,
        Iy=section.second_moment,
        Iz=section.second_moment,
        J=section.polar_moment,
        Ip=section.polar_moment,
    )


def stress_parameters(case: Case) -> dict:
    """The keywords of :func:`~elastokin.solve.stress.equivalent_stress` for the case's links:
    E and G (Pa), the section radius r (m) and the stress formula."""
    mech = case.mechanism
    return {"E": mech.link_material.youngs_modulus, "G": mech.link_material.shear_modulus,
            "r": mech.section.radius, "formula": case.stress_formula}


def build_assembler(case: Case, poses, kin) -> SystemAssembler:
    """The system assembler of the case along the given motion."""
    mech, disc = case.mechanism, case.discretization
    props = beam_properties(mech.link_material, mech.section)
    link = link_model(disc.element, disc.elements_per_link, props, disc.stations_per_element,
                      shear_coefficient(case), case.model.joint_stiffness)
    structure = structure_history(link, mech, poses, kin)
    assembler = SystemAssembler(link, structure)
    if case.model.geometric_stiffness:
        from .prestress import static_axial_forces

        # the links' axial forces of the nominal loads, instant by instant (docs/model.md §7.3)
        assembler = SystemAssembler(link, structure, static_axial_forces(assembler))
    return assembler


def shear_coefficient(case: Case) -> float | None:
    """κ of the case's shear-deformable links (docs/model.md §4.6), or None (Euler-Bernoulli)."""
    if not case.model.shear_deformation:
        return None
    kappa = case.model.shear_coefficient
    if kappa == "cowper":
        from ..fe.timoshenko import cowper_coefficient

        return cowper_coefficient(case.mechanism.link_material.poisson_ratio)
    return float(kappa)


def frequencies_at(assembler: SystemAssembler, instants, n_modes: int, time) -> np.ndarray:
    """Lowest natural frequencies (len(instants), n_modes), Hz, at the given instant indices."""
    out = np.empty((len(instants), n_modes))
    blocks = UncoupledBlocks()          # the poses of a path share them
    for i, k in enumerate(instants):
        M, K = assembler.banded_matrices(k)
        out[i] = natural_frequencies(K, M, n_modes, where=f"t = {time[k]:.4g} s",
                                     blocks=blocks)
    return out


def rayleigh_coefficients(ratios, frequencies) -> tuple[float, float]:
    """(a, b) of C = a M + b K giving damping ratios ζ_i at frequencies f_i (Hz):
    ζ_i = a / (2 ω_i) + b ω_i / 2."""
    w = 2 * np.pi * np.asarray(frequencies, float)
    A = np.array([[1 / (2 * w[0]), w[0] / 2], [1 / (2 * w[1]), w[1] / 2]])
    a, b = np.linalg.solve(A, np.asarray(ratios, float))
    return float(a), float(b)


def rigid_actuator_forces(case: Case, poses, kin) -> tuple[np.ndarray, np.ndarray]:
    """Actuator forces (n_t, n_l), tension positive, and revolute constraint forces on the
    platform along the revolute axes (n_t, n_r), N, that move the rigid platform along its
    nominal path with two-force limbs (platform weight and inertia; link masses neglected)."""
    mech = case.mechanism
    axes = mech.revolute_limbs
    W = kinematics.wrench_matrix(kin, list(axes), list(axes.values()))
    pf = mech.platform
    I_world = poses.rotation @ pf.inertia @ np.swapaxes(poses.rotation, -1, -2)
    w, dw = poses.angular_velocity, poses.angular_acceleration
    Iw = (I_world @ w[..., None])[..., 0]
    required = np.concatenate([pf.mass * (poses.acceleration - mech.gravity),
                               (I_world @ dw[..., None])[..., 0] + cross(w, Iw)], axis=-1)
    push = np.linalg.solve(np.swapaxes(W, -1, -2), required[..., None])[..., 0]
    n_l = len(mech.limbs)
    # W's rows are forces on the platform along e_m (away from the base): a push; report tension
    return -push[:, :n_l], push[:, n_l:]


class ModelValidityWarning(UserWarning):
    """The case runs outside the assumptions of linear KED (small deformation, no buckling)."""


def buckling_ratio(case: Case, least_axial_strain: np.ndarray, exposed_length: np.ndarray
                   ) -> np.ndarray:
    """Largest compressive axial force of each link over its Euler load, (n_t, n_l), from each
    link's least axial strain over its stations (n_t, n_l).

    The exposed link is clamped at the cylinder exit and pinned at the spherical joint:
    P_cr = π² E I / (0.6992 L)² = 20.19 E I / L² (Timoshenko & Gere, *Theory of Elastic
    Stability*, §2.5). Without geometric stiffness (``model.geometric_stiffness``) the model
    cannot see buckling, so near 1 its results are void.
    """
    mat, sec = case.mechanism.link_material, case.mechanism.section
    compression = np.maximum(0.0, -mat.youngs_modulus * sec.area * least_axial_strain)
    critical = 20.19 * mat.youngs_modulus * sec.second_moment / exposed_length**2
    return compression / critical


def _percent(fraction: float) -> str:
    """``fraction`` in per cent, whole below 10,000 %, in three digits above."""
    return f"{100 * fraction:.0f}%" if fraction < 100 else f"{100 * fraction:.3g}%"


def validity_warnings(case: Case, displacement, exposed_length, ratio, time) -> list[str]:
    """Warnings where the linear model is used outside its assumptions."""
    notes = []
    sag = np.abs(displacement[:, :3]).max()
    shortest = exposed_length.min()
    if sag > 0.01 * shortest:
        notes.append(f"small-deformation assumption violated: platform displacement error "
                     f"{sag:.3g} m is {_percent(sag / shortest)} of the shortest exposed link "
                     f"({shortest:.3g} m); linear KED results are not physical")
    k, m = np.unravel_index(np.argmax(ratio), ratio.shape)
    if ratio[k, m] > 0.5:
        model = ("geometric stiffness of the nominal loads only" if
                 case.model.geometric_stiffness else "no geometric stiffness in the model")
        notes.append(f"limb {case.mechanism.limbs[m].name} at t = {time[k]:.4g} s: axial "
                     f"compression is {ratio[k, m]:.2g} times its Euler buckling load "
                     f"({model})")
    return notes


def quasi_static_start(case: Case, n_dof: int, delta: float = 1e-4):
    """The quasi-static state at t = 0: u_s = K⁻¹ Q and its first two rates.

    The rates come from u_s at t = 0, δ, 2δ (one-sided second-order differences, δ = 0.1 ms,
    independent of the time step, so that every step size starts from the same state). Starting
    from the acceleration of the equation itself, M⁻¹(Q − C u̇ − K u), would put the damping force
    of the stiff, unresolved modes into ü_0, and average-acceleration Newmark, which does not
    dissipate, would carry that as an oscillation at the Nyquist frequency.
    """
    times = np.array([0.0, delta, 2 * delta])
    poses = nominal_motion(case, times)
    assembler = build_assembler(case, poses, limb_kinematics(case, poses)[0])
    u = np.array([solve(assembler.banded_matrices(i)[1], assembler.load(i)) for i in range(3)])
    v0 = (-3 * u[0] + 4 * u[1] - u[2]) / (2 * delta)
    a0 = (u[0] - 2 * u[1] + u[2]) / delta**2
    return u[0], v0, a0


def simulate(case: Case, progress: Callable[[int], None] | None = None, threads: int = 1
             ) -> CaseResult:
    """Run one case: Newmark integration of the KED equations along the trajectory, stresses at
    every step, natural frequencies at ``case.modal.n_instants`` instants.

    ``threads`` ≥ 2 reduces each block of steps (energy balance, stresses) on a second thread
    while the next block is integrated (:func:`~elastokin.solve.marching.march`): the same
    results, sooner where a second core is free.

    Raises
    ------
    WorkspaceError
        The trajectory leaves the workspace or comes near a singular pose.
    SingularConfigurationError
        A system matrix is singular or not positive definite.
    """
    integ, mech = case.integration, case.mechanism
    n_steps = integ.n_steps(case.trajectory.duration)
    time = integ.time_step * np.arange(n_steps + 1)
    pool = ThreadPoolExecutor(max_workers=1) if threads > 1 else None
    with pool or nullcontext():
        with phase(f"{case.name}: kinematics and structure ({n_steps} steps)"):
            poses = nominal_motion(case, time)
            kin = case_kinematics(case, poses)
            # the workspace check beside the structure: its refusal comes first either way
            checked = beside(pool, workspace_report, case, kin)
            try:
                assembler = build_assembler(case, poses, kin)
            except Exception:
                checked.result()
                raise
            workspace = checked.result()
            check_range(case.settings, assembler, poses, 0, "t = 0 s")

        n_modes = case.modal.n_modes
        if n_modes > assembler.n_dof:
            raise ConfigError(f"modal.n_modes: expected at most the model's {assembler.n_dof} "
                              f"DOF, got {n_modes!r}")
        if case.damping.frequencies is None:
            f_damp = tuple(frequencies_at(assembler, [0], 2, time)[0])
        else:
            f_damp = case.damping.frequencies
        a, b = rayleigh_coefficients(case.damping.ratios, f_damp)
        damping = Rayleigh(a, b) if (a != 0 or b != 0) else None

        n = assembler.n_dof
        if integ.initial_state == "static":
            u0, v0, a0 = quasi_static_start(case, n)
        else:
            u0, v0 = np.zeros(n), np.zeros(n)
            a0 = initial_acceleration(assembler.step(0, damping), u0, v0)
        kept = (centre_line_steps(n_steps + 1, case.output.centre_line_every)
                if case.output.centre_line_every else ())
        # the modes and the rigid-body forces: on the second thread, while the main one
        # integrates the first blocks of steps (their loads then computed on the main
        # thread, their reductions waiting for the second); without it, now
        instants = np.unique(np.round(np.linspace(0, n_steps, case.modal.n_instants)
                                      ).astype(int))
        modes = beside(pool, _in_phase, f"{case.name}: modes at {len(instants)} instants",
                        frequencies_at, assembler, instants, n_modes, time)
        rigid = beside(pool, rigid_actuator_forces, case, poses, kin)
        # the whole trajectory in compiled loops, marched in blocks of instants: loads, steps,
        # energy terms and stresses of a block at a time (only the outputs grow with the path)
        with phase(f"{case.name}: integration, energy balance, strains and stresses ({n} DOF)"):
            path = march(assembler, integ.time_step, u0, v0, a0, beta=integ.beta,
                         gamma=integ.gamma, damping=damping, keep=kept, progress=progress,
                         pool=pool, **stress_parameters(case))
        freq = modes.result()
        actuator, constraint = rigid.result()
    history, balance, sigma = path.platform, path.balance, path.equivalent_stress
    check_finite_results(case.settings, time, {
        "platform displacement error": history.displacement[:, :6],
        "platform velocity error": history.velocity[:, :6],
        "platform acceleration error": history.acceleration[:, :6],
        "equivalent stress": sigma, "actuator force": actuator,
        "constraint force": constraint, "least axial strain": path.least_axial_strain,
        **{f"energy balance ({name})": getattr(balance, name)
           for name in EnergyBalance.__dataclass_fields__}})
    check_finite_results(case.settings, time[instants], {"natural frequencies": freq})
    ratio = buckling_ratio(case, path.least_axial_strain, kin.length - mech.cylinder_length)
    notes = validity_warnings(case, history.displacement, kin.length - mech.cylinder_length,
                              ratio, time)
    for note in notes:
        warnings.warn(note, ModelValidityWarning, stacklevel=2)
    centre_lines = None
    if case.output.centre_line_every:
        centre_lines = centre_lines_at(case, assembler, kin, path.kept_steps, path.kept_states)
    return CaseResult(
        time=time,
        platform_position=poses.position,
        displacement_error=history.displacement[:, :6],
        velocity_error=history.velocity[:, :6],
        acceleration_error=history.acceleration[:, :6],
        limb_length=kin.length,
        exposed_length=kin.length - mech.cylinder_length,
        condition_number=workspace.condition_number,
        actuator_force=actuator,
        constraint_force=constraint,
        station_fraction=assembler.link.station_fraction,
        equivalent_stress=sigma,
        buckling_ratio=ratio,
        warnings=tuple(notes),
        modal_time=time[instants],
        natural_frequency=freq,
        balance=balance,
        rayleigh=(a, b),
        damping_frequencies=tuple(float(f) for f in f_damp),
        n_dof=n,
        centre_lines=centre_lines,
    )


def _in_phase(label: str, fn, *args):
    """``fn(*args)`` logged as the phase ``label`` (:func:`elastokin.io.log.phase`)."""
    with phase(label):
        return fn(*args)


def centre_line_steps(n_t: int, every: int) -> np.ndarray:
    """The steps whose centre lines a case keeps: every ``every``-th of ``n_t`` and the last."""
    return np.unique(np.r_[np.arange(0, n_t, every), n_t - 1])


def centre_lines_at(case: Case, assembler: SystemAssembler, kin, steps: np.ndarray,
                    states: np.ndarray) -> dict:
    """The links' undeformed centre lines and their elastic displacement (fixed frame, m) at
    ``steps`` (:func:`centre_line_steps`) of the system's displacement ``states`` (n_k, n_dof):
    ``step`` (n_k,), ``centre_line`` and ``deflection`` (n_k, n_l, n_s, 3), ``cylinder_exit``
    (n_k, n_l, 3)."""
    l_o = case.mechanism.cylinder_length
    exposed = kin.length[steps] - l_o
    along = l_o + exposed[..., None] * assembler.link.station_fraction
    line = (case.mechanism.base_points[None, :, None]
            + along[..., None] * kin.direction[steps][:, :, None])
    return {"step": steps, "centre_line": line, "cylinder_exit": line[:, :, 0],
            "deflection": station_deflection(assembler, states, steps)}
