"""The study specification: a base case plus sweeps, and the cases they need.

A study configuration (``config/config.yaml``, documented in ``config/README.md``) names a base case
file, optional ``overrides`` of its dotted keys and ``sweeps``. A sweep varies case keys either
together (``parameters``: equal-length lists, one dimension) or as a grid (``product``: one
dimension per key); a sweep without parameters is the base case along its trajectory (the pose
dependence). Every case is named from what it changes with respect to the base case
(``platform.mass=26.28`` → ``platform_mass-26.28``), so a case shared by several sweeps, or equal to
the base case (``base``), is computed once.

Downstream, :mod:`elastokin.study.sweeps` concatenates the case datasets of a sweep,
:mod:`elastokin.study.indicators` reduces them to trend indicators and
:mod:`elastokin.study.claims` tests the source paper's claims on those.

>>> study = load_study("config/config.yaml")                      # doctest: +SKIP
>>> study.sweeps["platform_mass"].cases                           # doctest: +SKIP
('platform_mass-26.28', 'platform_mass-31.28', 'base', 'platform_mass-41.28', ...)
"""

from __future__ import annotations

import copy
import functools
import warnings
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import ConfigError, ConfigWarning, WorkspaceError
from ..io import yamltext
from ..model.config import build_case
from ..model.grid import MASK_REASONS, grid_masks
from ..model.schema import validate_against
from ..model.settings import apply_overrides, read_settings
from ..provenance import data_digest
from .execution import DEFAULT_EXECUTION, chunks_of, execution_settings, halves
from .figures import Figure, figure_spec
from .names import BASE, CASE_NAME, _override
from .optimisation import OptimisationSpec, corner_designs, design_settings, optimisation_spec
from .readings import Reading, build_readings
from .sensitivity import SobolSpec, points, sample, sobol_spec
from .sweep_cases import (  # noqa: F401 (Parameter: re-exported, part of the study's API)
    Parameter,
    Sweep,
    _checked,
    _preflight,
    sweep_from_spec,
)

DEFAULT_CLAIM_OPTIONS = {
    "flat_tolerance": 0.01,
    "stress_reference": 6.0e6,
    "stress_tolerance": 0.25,
    "little_influence": 0.10,
    "pose_variation": 0.01,
    "little_influence_relative": 0.25,
    "tie_tolerance": 1.0e-6,
}
"""Thresholds of the claim tests (the schema's defaults; see config/README.md)."""

#: The report's chapters that need none of the study's cases (``report.chapters``): each runs
#: once a study, whatever its size.
FIXED_CHAPTERS = ("validation", "modes", "model_variants")

CASE_PROPERTIES = {
    "platform_mass_kg": ("kg", "platform mass"),
    "link_radius_m": ("m", "link radius"),
    "link_material": ("", "link material"),
    "platform_material": ("", "platform material"),
}
"""Per-case attributes kept as coordinates along a sweep's dimensions: (units, long name)."""

@dataclass(frozen=True, eq=False)
class Study:
    """A validated study: the base case settings, the cases, the sweeps and the figures."""

    base_settings: dict
    cases: dict[str, tuple[str, ...]]  # name -> dotted overrides of the base settings
    sweeps: dict[str, Sweep]
    figures: dict[str, Figure]
    claim_options: dict
    report: dict
    config: dict
    base_case_file: str
    execution: dict = field(default_factory=lambda: dict(DEFAULT_EXECUTION))
    sensitivity: SobolSpec | None = None
    sensitivity_cases: tuple[str, ...] = ()
    workspace: dict | None = None
    optimisation: OptimisationSpec | None = None
    readings: dict[str, Reading] = field(default_factory=dict)
    chunks: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def case_settings(self, name: str) -> dict:
        """The full settings (plain data) of case ``name``."""
        if name not in self.cases:
            known = ", ".join(self.cases)
            raise ConfigError(f"case {name!r} is not in the study; its cases are: {known}")
        settings = apply_overrides(self.base_settings, self.cases[name])
        settings["name"] = name
        return settings

    def chunk_of(self, case: str) -> str:
        """The name of the chunk that computes ``case``."""
        for chunk, cases in self.chunks.items():
            if case in cases:
                return chunk
        raise ConfigError(f"case {case!r} is not in the study")

    def stores_indicators_only(self, case: str) -> bool:
        """Whether the dataset of ``case`` keeps its indicators only (never the base case):
        a case of the sensitivity sample, or one that only the readings' half-step twins
        contain (:attr:`time_step_check_cases`), or any with ``execution.store: indicators``."""
        if case in self._indicator_cases:
            return True                 # there for what their indicators say: those only
        return self.execution["store"] == "indicators" and case != BASE

    @functools.cached_property
    def time_step_check_cases(self) -> tuple[str, ...]:
        """The cases that only the half-step twins of the readings' sweeps contain (and the
        readings' half-step base cases): they are there to check that a verdict holds at half
        the time step, which their indicators decide, so they keep those only. A case that
        another sweep also holds keeps what that sweep needs; the base case keeps its
        histories."""
        twins = {s for r in self.readings.values() for s in r.half_step_sweeps.values()}
        kept = {c for name, sweep in self.sweeps.items() if name not in twins
                for c in sweep.cases}
        candidates = [c for name in sorted(twins) for c in self.sweeps[name].cases]
        candidates += [r.half_step_base_case for r in self.readings.values()
                       if r.half_step_base_case]
        return tuple(dict.fromkeys(c for c in candidates if c not in kept and c != BASE))

    @functools.cached_property
    def _indicator_cases(self) -> frozenset[str]:
        return frozenset(self.sensitivity_cases) | frozenset(self.time_step_check_cases)

    def sweep_of_indicators(self, name: str) -> bool:
        """Whether the dataset of sweep ``name`` keeps its cases' indicators only (more than
        ``execution.sweep_histories_max_cases`` cases, or a case that stores its indicators
        only; :func:`~elastokin.study.sweeps.combine_sweep`): then the chunks' summaries hold
        all it needs."""
        cases = self.sweep(name).cases
        return (len(cases) > self.execution["sweep_histories_max_cases"]
                or any(self.stores_indicators_only(c) for c in cases))

    def sweep(self, name: str) -> Sweep:
        if name not in self.sweeps:
            raise ConfigError(f"sweep {name!r} is not in the study; its sweeps are: "
                              f"{', '.join(self.sweeps)}")
        return self.sweeps[name]

    @property
    def sweep_groups(self) -> dict[str, tuple[str, ...]]:
        """The sweeps by the job that combines them: those of each reading together (group
        ``<reading>``, for its sweeps ``<reading>--…``), and the study's own in two jobs of
        about equal numbers of cases, in their order (groups ``study.0`` and ``study.1``; one
        for a single sweep; a reading's name has no dot, so no group name is taken twice).

        A sweep job costs about 2 s to start (a new process and its imports), more than
        combining a reading's small sweep of indicators: the default study's 45 sweeps ran as
        45 jobs. The study's own sweeps keep their cases' histories and take seconds each; in
        one job, on one core, they held back every figure (the paper's four: 5 s), so two
        cores now combine them in two halves. One job a sweep would pay two more starts for
        no more cores."""
        own = [name for name in self.sweeps if "--" not in name]
        cut = halves([len(self.sweeps[name].cases) for name in own])
        own_group = {name: f"study.{int(k >= cut)}" for k, name in enumerate(own)}
        groups: dict[str, list[str]] = {}
        for name in self.sweeps:
            groups.setdefault(own_group.get(name) or name.split("--", 1)[0], []).append(name)
        return {group: tuple(names) for group, names in groups.items()}

    def figure(self, name: str) -> Figure:
        if name not in self.figures:
            raise ConfigError(f"figure {name!r} is not in the study; its figures are: "
                              f"{', '.join(self.figures)}")
        return self.figures[name]

    def sweep_figures(self, name: str) -> list[str]:
        """The names of the figures drawn from sweep ``name``, in the configuration's order."""
        self.sweep(name)
        return [figure for figure, spec in self.figures.items() if spec.sweep == name]

    def sweep_parameters(self) -> dict[str, dict[str, str]]:
        """``{sweep: {dimension name: dotted key}}``, what :func:`evaluate_claims` needs."""
        return {name: sweep.keys for name, sweep in self.sweeps.items()}

    def digest(self) -> str:
        """SHA-256 of the study configuration and the base case settings (canonical JSON)."""
        return data_digest({"study": self.config, "base_settings": self.base_settings})


@functools.cache
def study_schema() -> dict:
    """The JSON schema of a study configuration (``study/data/study.schema.yaml``)."""
    text = resources.files("elastokin.study").joinpath("data/study.schema.yaml").read_text()
    return yamltext.load(text)


def build_study(config: dict, config_dir: str | Path = ".", *,
                sample_cache: str | Path | None = None) -> Study:
    """Validate a study configuration (plain data) and build the :class:`Study`.

    Every case is built (the case schema and the plausibility checks) and its motion checked
    against the workspace on a coarse grid before anything runs; a warning that several cases
    share (the same material, say) is given once.

    Parameters
    ----------
    config
        The study configuration: ``base_case`` (a case file, relative to ``config_dir``),
        ``overrides`` (``{dotted key: value}``), ``sweeps``, optional ``execution``, ``claims``
        and ``report``.
    config_dir
        The directory that relative paths in ``config`` are resolved from.
    sample_cache
        A folder that keeps the sensitivity study's sample
        (:func:`~elastokin.study.sensitivity.sample`), for a caller that builds the same
        study again and again (the workflow, at every start).

    Raises
    ------
    ConfigError
        A bad key or value, with one line naming it; also when a case of a sweep is not a valid
        case or leaves the workspace.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        study = _build_study(config, config_dir, sample_cache)
    for message in dict.fromkeys(str(w.message) for w in caught):
        warnings.warn(message, ConfigWarning, stacklevel=2)
    return study


def _build_study(config: dict, config_dir: str | Path = ".",
                 sample_cache: str | Path | None = None) -> Study:
    """Validate a study configuration (plain data) and build the :class:`Study`.

    Parameters
    ----------
    config
        The study configuration: ``base_case`` (a case file, relative to ``config_dir``),
        ``overrides`` (``{dotted key: value}``), ``sweeps``, optional ``claims`` and ``report``.
    config_dir
        The directory that relative paths in ``config`` are resolved from.

    Raises
    ------
    ConfigError
        A bad key or value, with one line naming it; also when a case of a sweep is not a valid case.
    """
    validate_against(config, study_schema(), "study configuration")
    config = copy.deepcopy(config)
    known = {"base_case", "overrides", "sweeps", "claims", "report", "execution", "sensitivity",
             "workspace_map", "optimisation", "readings"}
    unknown = sorted(set(config) - known)
    if unknown:
        raise ConfigError(f"study configuration: unknown key {unknown[0]!r}; expected one of: "
                          f"{', '.join(sorted(known))}")
    if "base_case" not in config:
        raise ConfigError("study configuration: missing key 'base_case'")
    base_file = Path(config["base_case"])
    if not base_file.is_absolute():
        base_file = Path(config_dir) / base_file
    overrides = config.get("overrides") or {}
    if not isinstance(overrides, dict):
        raise ConfigError(f"overrides: expected a mapping of dotted keys to values, got "
                          f"{overrides!r}")
    base_settings = apply_overrides(read_settings(base_file),
                                    [_override(k, v) for k, v in overrides.items()])
    base_settings["name"] = BASE
    motions: set[str] = set()
    base = build_case(base_settings)
    try:   # the base case itself must be valid, and stay in the workspace
        _preflight(base, motions)
    except WorkspaceError as exc:
        raise ConfigError(f"base case: {exc}") from None

    cases: dict[str, tuple[str, ...]] = {BASE: ()}
    sweeps: dict[str, Sweep] = {}
    figures: dict[str, Figure] = {}
    sweep_specs = config.get("sweeps") or {}
    if not isinstance(sweep_specs, dict) or not sweep_specs:
        raise ConfigError(f"sweeps: expected a mapping of at least one sweep, got {sweep_specs!r}")
    for sweep_name, spec in sweep_specs.items():
        if not CASE_NAME.match(str(sweep_name)):       # a sweep's name is a file name too
            raise ConfigError(f"sweeps: expected sweep names of letters, digits, '_', '.', '-', "
                              f"got {sweep_name!r}")
        spec = spec or {}
        sweeps[sweep_name] = sweep = sweep_from_spec(sweep_name, spec, base_settings, {}, cases,
                                                     motions)
        for k, fig_spec in enumerate(spec.get("figures") or []):
            fig = figure_spec(sweep, fig_spec, f"sweeps.{sweep_name}.figures.{k}")
            if fig.name in figures:
                raise ConfigError(f"sweeps.{sweep_name}.figures.{k}: figure name {fig.name!r} "
                                  "is used twice")
            figures[fig.name] = fig

    readings, reading_sweeps = build_readings(
        config.get("readings"), sweep_specs, base_settings,
        lambda name, spec, changes, reading: sweep_from_spec(name, spec, base_settings, changes,
                                                              cases, motions, reading))
    sweeps.update(reading_sweeps)
    claims = {**DEFAULT_CLAIM_OPTIONS, **(config.get("claims") or {})}
    unknown = sorted(set(claims) - set(DEFAULT_CLAIM_OPTIONS))
    if unknown:
        raise ConfigError(f"claims: unknown key {unknown[0]!r}; expected one of: "
                          f"{', '.join(DEFAULT_CLAIM_OPTIONS)}")
    report = {"title": "Kineto-elastodynamic study of the 4-UPS-RPS parallel robot",
              "chapters": list(FIXED_CHAPTERS), **(config.get("report") or {})}
    sensitivity, sensitivity_cases = None, ()
    if config.get("sensitivity"):
        sensitivity, sensitivity_cases = _sensitivity_cases(config["sensitivity"], base_settings,
                                                            cases, motions, sample_cache)
    workspace = _workspace_settings(config.get("workspace_map"))
    if workspace is not None:
        _check_map_reaches_the_workspace(base, workspace)
    optimisation = None
    if config.get("optimisation"):
        optimisation = optimisation_spec(config["optimisation"], base_settings)
        for k, design in enumerate(corner_designs(optimisation)):   # the extremes must build
            _checked(design_settings(optimisation, base_settings, design, f"design-{k}"),
                     motions, "optimisation")
    execution = execution_settings(config.get("execution"))
    return Study(base_settings=base_settings, cases=cases, sweeps=sweeps, figures=figures,
                 claim_options=claims, report=report, config=config,
                 base_case_file=str(base_file), execution=execution,
                 sensitivity=sensitivity, sensitivity_cases=sensitivity_cases,
                 workspace=workspace, optimisation=optimisation, readings=readings,
                 chunks=chunks_of(sweeps, cases, execution["chunk_size"]))


def _sensitivity_cases(config: dict, base_settings: dict, cases: dict, motions: set[str],
                       sample_cache: str | Path | None = None):
    """The cases of a sensitivity study (``sobol-<k>``, the Saltelli sample in its order),
    each built and checked like a sweep's, added to ``cases``."""
    spec = sobol_spec(config)
    common = [_override(k, v) for k, v in (config.get("overrides") or {}).items()]
    names = []
    with warnings.catch_warnings(record=True) as caught:   # said once below, not per case
        warnings.simplefilter("always")
        for k, point in enumerate(points(spec, sample(spec, sample_cache))):
            name = f"sobol-{k:05d}"
            change_list = (*common, *(_override(key, v) for key, v in point.items()))
            settings = apply_overrides(base_settings, change_list)
            settings["name"] = name
            _checked(settings, motions, "sensitivity")
            cases[name] = change_list
            names.append(name)
    if caught:
        warnings.warn(f"sensitivity: {len(caught)} warnings over the sample's cases, e.g. "
                      f"{caught[0].message}", ConfigWarning, stacklevel=2)
    return spec, tuple(names)


def _workspace_settings(spec) -> dict | None:
    """The workspace map's grid: the points of ``x`` and ``y`` (m) and ``n_modes``; None
    without a map (the study schema has checked the keys and types)."""
    if not spec:
        return None
    out = {"n_modes": int(spec.get("n_modes", 3)),
           "orientation": [float(a) for a in spec["orientation"]] if "orientation" in spec
           else None}
    for axis in ("x", "y"):
        low, high = spec[axis]["range"]
        if not low < high:
            raise ConfigError(f"workspace_map.{axis}.range: expected [low, high] with "
                              f"low < high, got {[low, high]!r}")
        out[axis] = [float(v) for v in np.linspace(low, high, spec[axis].get("n", 21))]
    return out


def _check_map_reaches_the_workspace(base, workspace: dict) -> None:
    """Refuse a workspace map none of whose poses the base case can reach (a grid in
    millimetres, or beside the robot): its every value would be masked."""
    reasons = grid_masks(base, workspace["x"], workspace["y"], workspace["orientation"])
    if (reasons == 0).any():
        return
    counts = ", ".join(f"{int((reasons == k).sum())} {why}" for k, why in
                       enumerate(MASK_REASONS) if k and (reasons == k).any())
    x, y = workspace["x"], workspace["y"]
    raise ConfigError(f"workspace_map: none of its {reasons.size} poses (x {x[0]:g} to "
                      f"{x[-1]:g} m, y {y[0]:g} to {y[-1]:g} m) is in the base case's workspace "
                      f"({counts}); expected a grid of B's positions around the path, in metres")


def load_study(path: str | Path, overrides: dict | None = None) -> Study:
    """Read a study configuration file (YAML); relative paths resolve from its directory.

    ``overrides`` is merged into the top level of the file's configuration.
    """
    config = read_settings(path)
    config = {**(config or {}), **(overrides or {})}
    return build_study(config, Path(path).parent)


def study_meta(study: Study) -> dict:
    """What the report needs to know about the study (plain data)."""
    return {
        "title": study.report["title"],
        "chapters_left_out": [c for c in FIXED_CHAPTERS if c not in study.report["chapters"]],
        "digest": study.digest(),
        "base_case_file": Path(study.base_case_file).name,
        "overrides": study.config.get("overrides") or {},
        "claim_options": study.claim_options,
        "sweeps": {name: {"description": s.description, "mode": s.mode,
                          "parameters": [{"key": p.key, "name": p.name, "values": list(p.values),
                                          "units": p.units, "long_name": p.long_name}
                                         for p in s.parameters],
                          "cases": list(s.cases)} for name, s in study.sweeps.items()
                   if not s.reading},
        "readings": {name: r.as_dict() for name, r in study.readings.items()},
        "figures": {name: {"kind": f.kind, "sweep": f.sweep, "number": f.number,
                           "title": f.title, "caption": f.caption}
                    for name, f in study.figures.items()},
        "sweep_parameters": study.sweep_parameters(),
        "n_cases": len(study.cases),
    }
