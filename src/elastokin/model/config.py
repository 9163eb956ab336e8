"""Case configuration: YAML text → validated, frozen model objects.

A case is validated in two passes before anything runs: the JSON schema ``data/case.schema.yaml``
checks structure, types and ranges; :func:`build_case` checks what a schema cannot say (known
material names, consistent lengths, Newmark stability, a trajectory block that matches its kind).
Every failure raises :class:`~elastokin.errors.ConfigError` with one line naming the key, the value
and what was expected.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ..errors import ConfigError, ConfigWarning
from ..io import yamltext
from .joints import RIGID_JOINTS, JointStiffness
from .materials import Material, Section, builtin_materials
from .mechanism import Limb, Mechanism, Platform
from .schema import validate_against
from .settings import apply_overrides, plain_copy, read_settings

ElementKind = Literal["hermite5", "hermite3"]
InitialState = Literal["static", "rest"]
StressFormula = Literal["exact", "paper"]


@dataclass(frozen=True)
class TrajectorySpec:
    """The nominal platform motion: ``kind`` and its parameters (``circle``, ``constant``, ``quintic``)."""

    kind: str
    duration: float
    parameters: dict


@dataclass(frozen=True)
class Discretization:
    element: ElementKind
    elements_per_link: int
    stations_per_element: int


@dataclass(frozen=True)
class Integration:
    time_step: float
    beta: float
    gamma: float
    initial_state: InitialState

    def n_steps(self, duration: float) -> int:
        return round(duration / self.time_step)


@dataclass(frozen=True)
class Damping:
    ratios: tuple[float, float]
    frequencies: tuple[float, float] | None  # Hz; None: the first two at t = 0


@dataclass(frozen=True)
class Modal:
    n_modes: int
    n_instants: int


@dataclass(frozen=True)
class ModelOptions:
    """Model options beyond the paper (case key ``model``); the defaults are the paper's model.

    ``geometric_stiffness``: each link is stiffened (tension) or softened (compression) by its
    axial force of the nominal loads along the path (docs/model.md §7.3).

    ``shear_deformation``: Timoshenko links, shear strain and rotary inertia of bending
    (docs/model.md §4.6), with the ``hermite3`` element only; ``shear_coefficient`` κ, a number
    or ``"cowper"`` (6(1 + ν)/(7 + 6ν) of the solid circle, ν of the link material).

    ``joint_stiffness``: springs in place of the rigid clamp at the cylinder exit and the rigid
    spherical joint (:class:`~elastokin.model.joints.JointStiffness`, docs/model.md §4.7).
    """

    geometric_stiffness: bool = False
    shear_deformation: bool = False
    shear_coefficient: float | str = "cowper"
    joint_stiffness: JointStiffness = RIGID_JOINTS


@dataclass(frozen=True)
class Output:
    """What a case dataset keeps beyond its histories (case key ``output``).

    ``centre_line_every``: the links' deflected centre lines every this many steps and at the
    last step (0: not kept). ``compression``: how the case file stores its arrays, ``none`` or
    ``zlib`` (:func:`elastokin.io.netcdf.write_dataset`).
    """

    centre_line_every: int = 0
    compression: str = "none"


@dataclass(frozen=True, eq=False)
class Case:
    """A validated case: the mechanism (model) and how to analyse it.

    ``settings`` is the validated configuration as plain data; ``text`` its YAML form, stored in
    every dataset so that each result can be traced to its configuration.
    """

    name: str
    mechanism: Mechanism
    trajectory: TrajectorySpec
    discretization: Discretization
    integration: Integration
    damping: Damping
    modal: Modal
    stress_formula: StressFormula
    settings: dict
    model: ModelOptions = ModelOptions()
    output: Output = Output()

    @property
    def text(self) -> str:
        return yamltext.dump(self.settings, sort_keys=False)


def _model_options(model: dict) -> ModelOptions:
    options = dict(model)
    if "joint_stiffness" in options:
        joints = dict(options["joint_stiffness"])
        if isinstance(joints.get("clamp_translation"), dict):
            k = joints["clamp_translation"]
            joints["clamp_translation"] = (float(k["axial"]), float(k["lateral"]))
        options["joint_stiffness"] = JointStiffness(**joints)
    return ModelOptions(**options)


@cache
def case_schema() -> dict:
    """The JSON schema of a case configuration."""
    text = resources.files("elastokin.model").joinpath("data/case.schema.yaml").read_text()
    return yamltext.load(text)


def validate_settings(settings: Any) -> None:
    """Check ``settings`` against the case schema; raise ConfigError on the first violation."""
    validate_against(settings, case_schema(), "configuration")


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> Case:
    """Read, override and validate a case configuration file.

    Examples
    --------
    >>> case = load_case("config/reference.yaml", ["section.radius=0.002"])  # doctest: +SKIP
    """
    bad = [overrides] if isinstance(overrides, str) else [
        o for o in overrides if not isinstance(o, str)]
    if bad:
        raise ConfigError(f"overrides: expected a list of 'dotted.key=value' strings, got "
                          f"{bad[0]!r} ({type(bad[0]).__name__})")
    return build_case(apply_overrides(read_settings(path), overrides))


def _material(settings: dict, role: str) -> Material:
    """The material named at ``materials.<role>``."""
    return _material_named(settings, settings["materials"][role], f"materials.{role}")


def _material_named(settings: dict, name: str, key: str) -> Material:
    """The material ``name``, built in or under ``materials.custom``; ``key`` is where it is
    named, for the message."""
    custom = settings["materials"].get("custom", {})
    if name in custom:
        return Material(name=name, **{"source": "user-defined", **custom[name]})
    known = builtin_materials()
    if name not in known:
        choices = ", ".join(sorted({*known, *custom}))
        raise ConfigError(f"{key}: unknown material {name!r}; expected one of: {choices}")
    return known[name]


SLENDERNESS = 10.0
"""A link is a beam (Euler–Bernoulli) when its length is at least this many radii."""
SHEAR_MODULUS_TOLERANCE = 0.05
"""A material whose G differs from E / 2(1 + ν) by more than this fraction gets a warning."""
DEFAULT_LIMITS = {"max_memory_gib": 6.0, "max_hours": 6.0}
"""What one case may use before it is refused (``limits`` in the configuration overrides)."""


#: A spherical joint spring stiffer than this many times a link's axial stiffness (at its
#: longest exposed length) is warned of: measured on the reference path, 1e11 N/m (290 EA/L)
#: keeps the equation residual at 2.3e-11, 1e12 N/m (2900 EA/L) gives 3.1e-10.
STIFF_SPRING = 1e3


def _check_plausible(settings: dict, mechanism: Mechanism) -> None:
    """Refuse what cannot be meant, warn on what is unusual (after the schema's checks)."""
    mech = settings["mechanism"]
    radius, link = settings["section"]["radius"], mech["link_length"]
    exposed = mech["max_length"] - mech["cylinder_length"]
    if link < exposed:
        raise ConfigError(f"mechanism.link_length: expected at least max_length − "
                          f"cylinder_length = {exposed:.4g} m (the link must not leave the "
                          f"cylinder at full stroke), got {link!r}")
    if radius > link / SLENDERNESS:
        raise ConfigError(f"section.radius: expected at most a tenth of mechanism.link_length = "
                          f"{link / SLENDERNESS:.4g} m (a slender link, in metres), got "
                          f"{radius!r}")
    spherical = ((settings.get("model") or {}).get("joint_stiffness") or {}).get(
        "spherical_translation")
    axial = mechanism.link_material.youngs_modulus * mechanism.section.area / exposed
    if spherical is not None and spherical > STIFF_SPRING * axial:
        warnings.warn(ConfigWarning(
            f"model.joint_stiffness.spherical_translation: {spherical:.3g} N/m is over "
            f"{STIFF_SPRING:g} times a link's axial stiffness EA/L = {axial:.3g} N/m: the "
            "spring's opposing terms cancel to round-off of ε k/(EA/L) in the equations of "
            "motion (docs/model.md §4.7); leave it out (null) for a rigid joint"), stacklevel=3)
    for role, material in (("links", mechanism.link_material),
                           ("platform", mechanism.platform.material)):
        E, G, nu = material.youngs_modulus, material.shear_modulus, material.poisson_ratio
        isotropic = E / (2 * (1 + nu))
        if abs(G / isotropic - 1) > SHEAR_MODULUS_TOLERANCE:
            warnings.warn(ConfigWarning(
                f"materials.{role}: {material.name!r} has G = {G / 1e9:.4g} GPa, but E / 2(1 + ν)"
                f" = {isotropic / 1e9:.4g} GPa ({G / isotropic - 1:+.0%}); G is used as given "
                "(torsion frequencies depend on it)"), stacklevel=3)


def model_dof(settings: dict) -> tuple[int, int]:
    """(system DOF, link-vector entries) of a case's model, from its configuration alone:
    6 + n_l × the free DOF of a link (docs/model.md §5.1, §4.7)."""
    disc = settings["discretization"]
    joints = (settings.get("model") or {}).get("joint_stiffness") or {}
    compliant = {key: joints.get(key) is not None
                 for key in ("clamp_translation", "clamp_rotation", "spherical_translation")}
    hermite5 = disc["element"] == "hermite5"
    per_node = 9 if hermite5 else 6
    n_e = disc["elements_per_link"]
    n_link = (n_e + 1) * per_node + 3 * compliant["spherical_translation"]
    # fixed: the clamp's 6 (a compliant clamp frees its own), the 3 tied to the platform (the
    # joint node's if the spherical joint is compliant, freeing the tip's), hermite5's 3
    # curvatures at the tip
    fixed = (6 - 3 * compliant["clamp_translation"] - 3 * compliant["clamp_rotation"] + 3
             + (3 if hermite5 else 0))
    n_l = len(settings["mechanism"]["limbs"])
    return 6 + n_l * (n_link - fixed), n_link


def estimate_resources(settings: dict, n_steps: int) -> tuple[float, float]:
    """(bytes, seconds) that a case is expected to need: its histories (steps × DOF), the
    scale vectors and the stress stations, and a time per step measured on the reference case
    (20 µs a step for 171 DOF, growing with the DOF), with what the model options add: the
    DOF of compliant joints, the static states and element forces of the geometric stiffness,
    the weighted terms of shear-deformable links (measured: about 3 times the time a step)."""
    disc = settings["discretization"]
    model = settings.get("model") or {}
    per_node = 9 if disc["element"] == "hermite5" else 6
    n_l = len(settings["mechanism"]["limbs"])
    n_e = disc["elements_per_link"]
    n_dof, n_link = model_dof(settings)
    n_st = n_e * disc["stations_per_element"] + 1
    n_t = n_steps + 1
    per_instant = 3 * n_dof + n_l * (2 * n_link + 10 * n_st + 60)
    if model.get("geometric_stiffness"):
        per_instant += n_dof + n_l * (n_e + 2 * per_node)
    if model.get("shear_deformation"):
        per_instant += n_l * 2 * 6 * 3 + n_l * 4 * 6 * 2 * n_link // per_node
    memory = 8.0 * n_t * per_instant
    seconds = n_t * 25e-6 * max(n_dof / 171, 1.0) * (3.0 if model.get("shear_deformation")
                                                       else 1.0)
    return memory, seconds


def _format_bytes(n: float) -> str:
    for unit, size in (("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1024:.3g} kiB"


def _check_resources(settings: dict, n_steps: int) -> None:
    limits = {**DEFAULT_LIMITS, **(settings.get("limits") or {})}
    memory, seconds = estimate_resources(settings, n_steps)
    steps = f"{n_steps}" if n_steps < 1e9 else f"{n_steps:.3g}"
    what = (f"{steps} steps × {settings['discretization']['elements_per_link']} elements a "
            "link")
    if memory > limits["max_memory_gib"] * (1 << 30):
        raise ConfigError(f"limits.max_memory_gib: the case needs an estimated "
                          f"{_format_bytes(memory)} of memory ({what}); expected at most "
                          f"{limits['max_memory_gib']:g} GiB (raise the limit with --set "
                          "limits.max_memory_gib=...)")
    if seconds > limits["max_hours"] * 3600:
        raise ConfigError(f"limits.max_hours: the case needs an estimated {seconds / 3600:.3g} h "
                          f"({what}); expected at most {limits['max_hours']:g} h (raise the limit "
                          "with --set limits.max_hours=...)")


def build_case(settings: dict, *, schema_checked: bool = False) -> Case:
    """Validate ``settings`` (plain data) and build the :class:`Case`; ``schema_checked``: the
    caller has shown that they satisfy the case schema (a valid case changed at keys whose
    new values are valid there, :func:`elastokin.model.schema.valid_at`), so only the checks
    beyond the schema run."""
    if not schema_checked:
        validate_settings(settings)
    settings = plain_copy(settings)
    mech = settings["mechanism"]

    limbs = []
    for k, limb in enumerate(mech["limbs"]):
        axis = limb.get("revolute_axis")
        if limb["base_joint"] == "revolute":
            if axis is None:
                raise ConfigError(f"mechanism.limbs.{k}.revolute_axis: missing; a revolute base "
                                  "joint needs its axis")
            if np.linalg.norm(axis) < 1e-12:
                raise ConfigError(f"mechanism.limbs.{k}.revolute_axis: expected a non-zero "
                                  f"vector, got {axis!r}")
            axis = np.asarray(axis, float) / np.linalg.norm(axis)
        elif axis is not None:
            raise ConfigError(f"mechanism.limbs.{k}.revolute_axis: given for a universal joint; "
                              "only revolute joints have one")
        limbs.append(Limb(name=limb["name"], base_joint=limb["base_joint"],
                          base_point=np.asarray(limb["base_point"], float),
                          platform_point=np.asarray(limb["platform_point"], float),
                          revolute_axis=axis))
    names = [limb.name for limb in limbs]
    if len(set(names)) != len(names):
        raise ConfigError(f"mechanism.limbs: limb names must be unique, got {names!r}")
    n_constraints = len(limbs) + sum(limb.base_joint == "revolute" for limb in limbs)
    if n_constraints != 6:
        raise ConfigError(f"mechanism.limbs: expected limbs and revolute constraints to fix the "
                          f"platform's 6 DOF, got {len(limbs)} limbs + "
                          f"{n_constraints - len(limbs)} revolute constraints = {n_constraints}")
    if not mech["min_length"] < mech["max_length"]:
        raise ConfigError(f"mechanism.max_length: expected more than min_length = "
                          f"{mech['min_length']!r}, got {mech['max_length']!r}")
    if not mech["cylinder_length"] < mech["min_length"]:
        raise ConfigError(f"mechanism.cylinder_length: expected less than min_length = "
                          f"{mech['min_length']!r} (the flexible link must stick out), got "
                          f"{mech['cylinder_length']!r}")

    platform_settings = settings["platform"]
    inertia_per_mass = np.asarray(platform_settings["inertia_per_mass"], float)
    if not np.allclose(inertia_per_mass, inertia_per_mass.T, rtol=0, atol=1e-12) or \
            np.linalg.eigvalsh(inertia_per_mass).min() <= 0:
        raise ConfigError(f"platform.inertia_per_mass: expected a symmetric positive-definite "
                          f"3x3 matrix, got {platform_settings['inertia_per_mass']!r}")
    platform_material = _material(settings, "platform")
    reference_material = _material_named(settings, platform_settings["reference_material"],
                                         "platform.reference_material")
    mass = platform_settings["mass"] * platform_material.density / reference_material.density

    mechanism = Mechanism(
        limbs=tuple(limbs),
        cylinder_length=float(mech["cylinder_length"]),
        link_length=float(mech["link_length"]),
        min_length=float(mech["min_length"]),
        max_length=float(mech["max_length"]),
        max_condition_number=float(mech["max_condition_number"]),
        wrench_length_scale=float(mech["wrench_length_scale"]),
        plane_tolerance=float(mech["plane_tolerance"]),
        section=Section(radius=float(settings["section"]["radius"])),
        link_material=_material(settings, "links"),
        platform=Platform(material=platform_material, mass=mass,
                          inertia=mass * inertia_per_mass),
        gravity=np.asarray(settings["gravity"], float),
    )

    trajectory = settings["trajectory"]
    kind = trajectory["kind"]
    if kind not in trajectory:
        raise ConfigError(f"trajectory.{kind}: missing; trajectory.kind = {kind!r} needs its "
                          f"parameters under trajectory.{kind}")
    if kind == "quintic" and trajectory["quintic"].get("move_duration", 0) > trajectory["duration"]:
        raise ConfigError(f"trajectory.quintic.move_duration: expected at most trajectory.duration"
                          f" = {trajectory['duration']!r}, got "
                          f"{trajectory['quintic']['move_duration']!r}")

    integ = settings["integration"]
    if integ["beta"] < integ["gamma"] / 2:
        raise ConfigError(f"integration.beta: expected >= gamma/2 = {integ['gamma'] / 2!r} "
                          f"(unconditional stability, 2 beta >= gamma >= 1/2), got {integ['beta']!r}")
    duration, dt = trajectory["duration"], integ["time_step"]
    n_steps = round(duration / dt)
    if n_steps < 1 or not math.isclose(n_steps * dt, duration, rel_tol=1e-9):
        raise ConfigError(f"integration.time_step: expected a step that divides trajectory.duration"
                          f" = {duration!r} s into whole steps, got {dt!r}")
    n_instants = settings["modal"]["n_instants"]
    if n_instants > n_steps + 1:
        raise ConfigError(f"modal.n_instants: expected at most the {n_steps + 1} time instants of "
                          f"the integration, got {n_instants!r}")

    freqs = settings["damping"]["frequencies"]
    if freqs != "auto" and not freqs[0] < freqs[1]:
        raise ConfigError(f"damping.frequencies: expected two increasing frequencies in Hz, got "
                          f"{freqs!r}")

    model = settings.get("model", {})
    if model.get("shear_deformation") and settings["discretization"]["element"] != "hermite3":
        raise ConfigError("model.shear_deformation: needs discretization.element = hermite3 (no "
                          f"shear-deformable {settings['discretization']['element']} element), "
                          "got model.shear_deformation = true")
    if model.get("shear_deformation") and model.get("geometric_stiffness"):
        raise ConfigError("model.shear_deformation: not available together with "
                          "model.geometric_stiffness (no shear-deformable geometric stiffness)")

    _check_plausible(settings, mechanism)
    _check_resources(settings, n_steps)

    return Case(
        name=settings["name"],
        mechanism=mechanism,
        trajectory=TrajectorySpec(kind=kind, duration=float(duration),
                                  parameters=dict(trajectory[kind])),
        discretization=Discretization(**settings["discretization"]),
        integration=Integration(**integ),
        damping=Damping(ratios=tuple(settings["damping"]["ratios"]),
                        frequencies=None if freqs == "auto" else tuple(freqs)),
        modal=Modal(**settings["modal"]),
        stress_formula=settings["stress"]["formula"],
        settings=settings,
        model=_model_options(settings.get("model", {})),
        output=Output(**settings.get("output", {})),
    )
