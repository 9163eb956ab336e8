"""Case configuration: YAML text → validated, frozen model objects.

A case is validated in two passes before anything runs: the JSON schema ``data/case.schema.yaml``
checks structure, types and ranges; :func:`build_case` checks what a schema cannot say (known
material names, consistent lengths, Newmark stability, a trajectory block that matches its kind).
Every failure raises :class:`~elastokin.errors.ConfigError` with one line naming the key, the value
and what was expected.
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import jsonschema
import numpy as np
import yaml

from ..errors import ConfigError
from .materials import Material, Section, builtin_materials
from .mechanism import Limb, Mechanism, Platform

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

    @property
    def text(self) -> str:
        return yaml.safe_dump(self.settings, sort_keys=False)


class _Loader(yaml.SafeLoader):
    """YAML loader that reads ``1e-4`` and ``72.0e9`` as numbers (YAML 1.2), not strings."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"""),
    list("-+0123456789"),
)


def load_yaml(text: str):
    """Parse YAML text with numbers in exponent notation read as floats."""
    return yaml.load(text, Loader=_Loader)


@cache
def case_schema() -> dict:
    """The JSON schema of a case configuration."""
    text = resources.files("elastokin.model").joinpath("data/case.schema.yaml").read_text()
    return yaml.safe_load(text)


def _key(path) -> str:
    return ".".join(str(p) for p in path) or "<top level>"


def _describe(error: jsonschema.ValidationError) -> str:
    """One line: the key, the value given and what was expected."""
    key, value, rule, expected = (
        _key(error.absolute_path), error.instance, error.validator, error.validator_value
    )
    if rule == "additionalProperties":
        extra = sorted(set(value) - set(error.schema.get("properties", {})))
        known = ", ".join(sorted(error.schema.get("properties", {})))
        return f"{key}: unknown key {extra[0]!r}; expected one of: {known}"
    if rule == "required":
        missing = [k for k in expected if k not in value]
        return f"{key}: missing key {missing[0]!r}"
    if rule == "enum":
        return f"{key}: expected one of {', '.join(map(repr, expected))}, got {value!r}"
    if rule == "type":
        return f"{key}: expected {expected}, got {value!r}"
    if rule in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        relation = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=",
                    "exclusiveMaximum": "<"}[rule]
        return f"{key}: expected a number {relation} {expected}, got {value!r}"
    if rule in ("minItems", "maxItems"):
        return f"{key}: expected a list of {'at least' if rule == 'minItems' else 'at most'} "\
               f"{expected} items, got {value!r}"
    if rule == "oneOf" and key.endswith("frequencies"):
        return f"{key}: expected 'auto' or a list of two positive frequencies in Hz, got {value!r}"
    if rule == "pattern":
        return f"{key}: expected a name of letters, digits, '_', '.', '-', got {value!r}"
    return f"{key}: {error.message}"


def validate_settings(settings: Any) -> None:
    """Check ``settings`` against the case schema; raise ConfigError on the first violation."""
    if not isinstance(settings, dict):
        raise ConfigError(f"configuration: expected a mapping of keys, got {settings!r}")
    validator = jsonschema.Draft202012Validator(case_schema())
    errors = sorted(validator.iter_errors(settings), key=lambda e: (list(map(str, e.path)),
                                                                    e.validator))
    if errors:
        raise ConfigError(_describe(errors[0]))


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``"dotted.key=value"``; the value is read as YAML (``0.002``, ``[1, 2]``, ``auto``)."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"--set: expected dotted.key=value, got {text!r}")
    try:
        parsed = load_yaml(value)
    except yaml.YAMLError as exc:
        raise ConfigError(f"--set {key}: value {value!r} is not valid YAML ({exc.problem})") from None
    return key.strip().split("."), parsed


def apply_overrides(settings: dict, overrides: list[str] | tuple[str, ...]) -> dict:
    """A copy of ``settings`` with each ``dotted.key=value`` override applied.

    List items are addressed by their index, e.g. ``mechanism.limbs.0.base_point=[0, -0.5, 0]``.
    """
    result = copy.deepcopy(settings)
    for text in overrides:
        path, value = parse_override(text)
        node = result
        for depth, part in enumerate(path[:-1]):
            node = _child(node, part, path[: depth + 1], create=True)
        last = path[-1]
        if isinstance(node, list):
            node[_index(node, last, path)] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ConfigError(f"--set {'.'.join(path)}: {'.'.join(path[:-1])} is not a mapping")
    return result


def _index(node: list, part: str, path: list[str]) -> int:
    if not part.lstrip("-").isdigit() or not -len(node) <= int(part) < len(node):
        raise ConfigError(f"--set {'.'.join(path)}: expected a list index in "
                          f"0..{len(node) - 1}, got {part!r}")
    return int(part)


def _child(node, part: str, path: list[str], create: bool):
    if isinstance(node, list):
        return node[_index(node, part, path)]
    if isinstance(node, dict):
        if part not in node and create:
            node[part] = {}
        return node[part]
    raise ConfigError(f"--set {'.'.join(path)}: {'.'.join(path[:-1])} is not a mapping")


def read_settings(path: str | Path) -> dict:
    """Read a YAML configuration file into plain data (no validation)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"configuration file {str(path)!r} does not exist")
    try:
        return load_yaml(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"configuration file {str(path)!r} is not valid YAML{where}") from None


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> Case:
    """Read, override and validate a case configuration file.

    Examples
    --------
    >>> case = load_case("config/reference.yaml", ["section.radius=0.002"])  # doctest: +SKIP
    """
    return build_case(apply_overrides(read_settings(path), overrides))


def _material(settings: dict, role: str) -> Material:
    name = settings["materials"][role]
    custom = settings["materials"].get("custom", {})
    if name in custom:
        return Material(name=name, **{"source": "user-defined", **custom[name]})
    known = builtin_materials()
    if name not in known:
        choices = ", ".join(sorted({*known, *custom}))
        raise ConfigError(f"materials.{role}: unknown material {name!r}; expected one of: {choices}")
    return known[name]


def build_case(settings: dict) -> Case:
    """Validate ``settings`` (plain data) and build the :class:`Case`."""
    validate_settings(settings)
    settings = copy.deepcopy(settings)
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
    reference_name = platform_settings["reference_material"]
    reference_material = _material({"materials": {**settings["materials"],
                                                  "reference": reference_name}}, "reference")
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
    )
