"""The parametric study: a base case plus sweeps, their datasets, trend indicators and claims.

A study configuration (``config/config.yaml``, documented in ``config/README.md``) names a base case
file, optional ``overrides`` of its dotted keys and ``sweeps``. A sweep varies case keys either
together (``parameters``: equal-length lists, one dimension) or as a grid (``product``: one
dimension per key); a sweep without parameters is the base case along its trajectory (the pose
dependence). Every case is named from what it changes with respect to the base case
(``platform.mass=26.28`` → ``platform_mass-26.28``), so a case shared by several sweeps, or equal to
the base case (``base``), is computed once.

Everything downstream reads datasets only: :func:`combine_sweep` concatenates the case datasets of a
sweep along its parameters (plain coordinates, no MultiIndex), :func:`indicator_table` reduces a
sweep dataset to trend indicators (a long table), and :func:`evaluate_claims` tests the source
paper's eleven claims (:data:`PAPER_CLAIMS`) against that table. :func:`run_study` does it all from
the Python API, without Snakemake, with joblib over the cases.

>>> study = load_study("config/config.yaml")                      # doctest: +SKIP
>>> study.sweeps["platform_mass"].cases                           # doctest: +SKIP
('platform_mass-26.28', 'platform_mass-31.28', 'base', 'platform_mass-41.28', ...)
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import itertools
import json
import math
import re
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from .atomic import atomic_write
from .config import apply_overrides, build_case, read_settings
from .errors import ConfigError, ElastokinError

BASE = "base"
"""Name of the base case."""

FigureKind = Literal["errors_time", "stress_time", "frequencies_time", "errors", "stress",
                     "frequency"]
TIME_KINDS = ("errors_time", "stress_time", "frequencies_time")
TREND_KINDS = ("errors", "stress", "frequency")
FIGURE_KINDS = TIME_KINDS + TREND_KINDS

Direction = Literal["rising", "falling", "flat"]
Verdict = Literal["reproduced", "not reproduced", "not tested"]

ERROR_QUANTITIES = ("displacement_error", "velocity_error", "acceleration_error")
"""Platform error quantities; their indicators use the translational magnitude."""

DEFAULT_CLAIM_OPTIONS = {
    "flat_tolerance": 0.01,
    "stress_reference": 6.0e6,
    "stress_tolerance": 0.25,
    "little_influence": 0.10,
    "pose_variation": 0.01,
}
"""Thresholds of the claim tests (the schema's defaults; see config/README.md)."""

_NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")


# --------------------------------------------------------------------------------------------
# The study configuration


@dataclass(frozen=True)
class Parameter:
    """One swept case key: ``key`` (dotted), the dimension ``name`` and the ``values``."""

    key: str
    name: str
    values: tuple
    units: str = ""
    long_name: str = ""

    @property
    def numeric(self) -> bool:
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in self.values)


@dataclass(frozen=True)
class Figure:
    """One figure: its file stem ``name``, ``kind``, source ``sweep`` and paper ``number``.

    ``axis`` describes the parameter axis of a trend figure: ``parameter`` (a dimension of the
    sweep), ``long_name``, ``units`` and ``scale`` (displayed value = scale × parameter value).
    ``hue`` is the other dimension of a two-dimensional sweep.
    """

    name: str
    kind: FigureKind
    sweep: str
    number: int | None
    title: str
    caption: str
    axis: dict = field(default_factory=dict)
    hue: str | None = None

    def as_dict(self) -> dict:
        """Plain data; ``Figure(**figure.as_dict())`` rebuilds it."""
        from dataclasses import asdict

        return asdict(self)


@dataclass(frozen=True)
class Sweep:
    """A sweep: ``parameters`` varied together (``mode='zip'``) or as a grid (``'product'``).

    ``cases`` lists the case names in C order over ``dims`` (shape ``shape``).
    """

    name: str
    mode: Literal["zip", "product"]
    parameters: tuple[Parameter, ...]
    cases: tuple[str, ...]
    description: str = ""

    @property
    def dims(self) -> tuple[str, ...]:
        if not self.parameters:
            return ()
        if self.mode == "zip":
            return (self.parameters[0].name,)
        return tuple(p.name for p in self.parameters)

    @property
    def shape(self) -> tuple[int, ...]:
        if not self.parameters:
            return ()
        if self.mode == "zip":
            return (len(self.parameters[0].values),)
        return tuple(len(p.values) for p in self.parameters)

    def points(self) -> list[dict[str, Any]]:
        """The parameter values of each case, ``{key: value}``, in the order of ``cases``."""
        if not self.parameters:
            return [{}]
        if self.mode == "zip":
            return [{p.key: p.values[i] for p in self.parameters} for i in range(self.shape[0])]
        return [dict(zip([p.key for p in self.parameters], combo))
                for combo in itertools.product(*(p.values for p in self.parameters))]

    @property
    def keys(self) -> dict[str, str]:
        """``{dimension or coordinate name: dotted case key}``."""
        return {p.name: p.key for p in self.parameters}

    def as_dict(self) -> dict:
        """Plain data (what a workflow rule passes to its script); see :meth:`from_dict`."""
        return {"name": self.name, "mode": self.mode, "description": self.description,
                "cases": list(self.cases),
                "parameters": [{"key": p.key, "name": p.name, "values": list(p.values),
                                "units": p.units, "long_name": p.long_name}
                               for p in self.parameters]}

    @classmethod
    def from_dict(cls, data: dict) -> Sweep:
        return cls(name=data["name"], mode=data["mode"], description=data.get("description", ""),
                   cases=tuple(data["cases"]),
                   parameters=tuple(Parameter(**{**p, "values": tuple(p["values"])})
                                    for p in data["parameters"]))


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

    def case_settings(self, name: str) -> dict:
        """The full settings (plain data) of case ``name``."""
        if name not in self.cases:
            known = ", ".join(self.cases)
            raise ConfigError(f"case {name!r} is not in the study; its cases are: {known}")
        settings = apply_overrides(self.base_settings, self.cases[name])
        settings["name"] = name
        return settings

    def sweep(self, name: str) -> Sweep:
        if name not in self.sweeps:
            raise ConfigError(f"sweep {name!r} is not in the study; its sweeps are: "
                              f"{', '.join(self.sweeps)}")
        return self.sweeps[name]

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
        return _digest({"study": self.config, "base_settings": self.base_settings})


def _digest(data) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def _override(key: str, value) -> str:
    """``key=value`` as :func:`~elastokin.config.apply_overrides` reads it: strings verbatim (read
    as YAML 1.2 like ``--set``, so ``1e-4`` is a number), anything else as JSON."""
    return f"{key}={value if isinstance(value, str) else json.dumps(value)}"


def format_value(value) -> str:
    """A parameter value as it appears in a case name: numbers to 6 significant digits.

    >>> format_value(26.28), format_value(0.016), format_value(0.30000000000000004), format_value(5)
    ('26.28', '0.016', '0.3', '5')
    """
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    text = str(value)
    if not _NAME.match(text):
        raise ConfigError(f"sweep value {value!r}: expected a number or a name of letters, "
                          "digits, '_', '.', '+', '-' (it becomes part of a file name)")
    return text


def case_name(changes: dict[str, Any]) -> str:
    """The case name of the changes ``{dotted key: value}`` to the base case (sorted by key).

    >>> case_name({}), case_name({"platform.mass": 26.28})
    ('base', 'platform_mass-26.28')
    >>> case_name({"materials.platform": "steel", "materials.links": "copper"})
    'materials_links-copper__materials_platform-steel'
    """
    if not changes:
        return BASE
    return "__".join(f"{key.replace('.', '_')}-{format_value(value)}"
                     for key, value in sorted(changes.items()))


def _get(settings, key: str):
    node = settings
    for part in key.split("."):
        if isinstance(node, list) and part.lstrip("-").isdigit() and \
                -len(node) <= int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            return _MISSING
    return node


_MISSING = object()


def _parameters(sweep_name: str, spec: dict, mode: str) -> tuple[Parameter, ...]:
    params = []
    for key, entry in (spec or {}).items():
        where = f"sweeps.{sweep_name}.{mode}.{key}"
        if isinstance(entry, list):
            entry = {"values": entry}
        if not isinstance(entry, dict) or not isinstance(entry.get("values"), list) or \
                not entry["values"]:
            raise ConfigError(f"{where}: expected a non-empty list of values or a mapping with "
                              f"'values', got {entry!r}")
        name = entry.get("name", key.replace(".", "_"))
        if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            raise ConfigError(f"{where}.name: expected an identifier, got {name!r}")
        values = tuple(entry["values"])
        for v in values:
            format_value(v)
        if len({format_value(v) for v in values}) != len(values):
            raise ConfigError(f"{where}.values: expected distinct values (to 6 significant "
                              f"digits), got {list(values)!r}")
        params.append(Parameter(key=key, name=name, values=values, units=entry.get("units", ""),
                                long_name=entry.get("long_name", key)))
    return tuple(params)


def build_study(config: dict, config_dir: str | Path = ".") -> Study:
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
    if not isinstance(config, dict):
        raise ConfigError(f"study configuration: expected a mapping of keys, got {config!r}")
    config = copy.deepcopy(config)
    known = {"base_case", "overrides", "sweeps", "claims", "report"}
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
    build_case(base_settings)  # the base case itself must be valid

    cases: dict[str, tuple[str, ...]] = {BASE: ()}
    sweeps: dict[str, Sweep] = {}
    figures: dict[str, Figure] = {}
    sweep_specs = config.get("sweeps") or {}
    if not isinstance(sweep_specs, dict) or not sweep_specs:
        raise ConfigError(f"sweeps: expected a mapping of at least one sweep, got {sweep_specs!r}")
    for sweep_name, spec in sweep_specs.items():
        if not re.match(r"^[A-Za-z0-9_.-]+$", str(sweep_name)):
            raise ConfigError(f"sweeps: expected sweep names of letters, digits, '_', '.', '-', "
                              f"got {sweep_name!r}")
        spec = spec or {}
        if "parameters" in spec and "product" in spec:
            raise ConfigError(f"sweeps.{sweep_name}: give either 'parameters' (varied together) "
                              "or 'product' (a grid), not both")
        mode = "product" if "product" in spec else "zip"
        section = "product" if mode == "product" else "parameters"
        params = _parameters(sweep_name, spec.get(section), section)
        if mode == "zip" and len({len(p.values) for p in params}) > 1:
            raise ConfigError(f"sweeps.{sweep_name}.parameters: parameters varied together need "
                              f"lists of equal length, got "
                              f"{ {p.key: len(p.values) for p in params} }")
        if len({p.name for p in params}) != len(params):
            raise ConfigError(f"sweeps.{sweep_name}: parameter names must be distinct")
        sweep = Sweep(name=sweep_name, mode=mode, parameters=params, cases=(),
                      description=spec.get("description", ""))
        names = []
        for point in sweep.points():
            settings = apply_overrides(base_settings, [_override(k, v) for k, v in point.items()])
            changes = {k: v for k, v in point.items() if _get(base_settings, k) != v}
            name = BASE if settings == base_settings else case_name(changes)
            change_list = tuple(_override(k, v) for k, v in sorted(changes.items()))
            if name in cases and cases[name] != change_list and \
                    apply_overrides(base_settings, cases[name]) != settings:
                raise ConfigError(f"sweeps.{sweep_name}: case {name!r} stands for two different "
                                  f"cases ({', '.join(cases[name])} and {', '.join(change_list)})"
                                  "; use values that differ in 6 significant digits")
            if name not in cases:
                settings["name"] = name
                try:
                    build_case(settings)
                except ConfigError as exc:
                    raise ConfigError(f"sweeps.{sweep_name}: case {name!r}: {exc}") from None
                cases[name] = change_list
            names.append(name)
        sweeps[sweep_name] = sweep = Sweep(name=sweep_name, mode=mode, parameters=params,
                                           cases=tuple(names), description=sweep.description)
        for k, fig_spec in enumerate(spec.get("figures") or []):
            fig = _figure(sweep, fig_spec, f"sweeps.{sweep_name}.figures.{k}")
            if fig.name in figures:
                raise ConfigError(f"sweeps.{sweep_name}.figures.{k}: figure name {fig.name!r} "
                                  "is used twice")
            figures[fig.name] = fig

    claims = {**DEFAULT_CLAIM_OPTIONS, **(config.get("claims") or {})}
    unknown = sorted(set(claims) - set(DEFAULT_CLAIM_OPTIONS))
    if unknown:
        raise ConfigError(f"claims: unknown key {unknown[0]!r}; expected one of: "
                          f"{', '.join(DEFAULT_CLAIM_OPTIONS)}")
    report = {"title": "Kineto-elastodynamic study of the 4-UPS-RPS parallel robot",
              **(config.get("report") or {})}
    return Study(base_settings=base_settings, cases=cases, sweeps=sweeps, figures=figures,
                 claim_options=claims, report=report, config=config,
                 base_case_file=str(base_file))


_KIND_TITLE = {
    "errors_time": "Platform displacement, velocity and acceleration errors along the path",
    "stress_time": "Equivalent stress of each limb along the path",
    "frequencies_time": "Natural frequencies along the path",
    "errors": "Platform errors vs {axis}",
    "stress": "Equivalent stress of the limbs vs {axis}",
    "frequency": "First natural frequency vs {axis}",
}
_KIND_STEM = {"errors_time": "errors_vs_time", "stress_time": "stress_vs_time",
              "frequencies_time": "frequencies_vs_time", "errors": "errors_vs_{axis}",
              "stress": "stress_vs_{axis}", "frequency": "frequency_vs_{axis}"}
_KIND_CAPTION = {
    "errors_time": "Elastic error of the platform reference point along the trajectory: "
                   "translation (left) and small rotation (right) in the fixed frame, with the "
                   "translational magnitude.",
    "stress_time": "Largest von Mises equivalent stress along the exposed link of each limb, "
                   "as the platform moves along the trajectory.",
    "frequencies_time": "Lowest natural frequencies of the instantaneous structure at the "
                        "sampled instants of the trajectory.",
    "errors": "Mean, RMS and maximum over the trajectory of the platform's translational "
              "displacement, velocity and acceleration error, for each case of the sweep.",
    "stress": "Mean over the trajectory (top) and maximum (bottom) of the largest equivalent "
              "stress along each limb's exposed link, for each case of the sweep.",
    "frequency": "First natural frequency of the mechanism: its mean over the trajectory and "
                 "its range (min to max) along the path, for each case of the sweep.",
}


def _figure(sweep: Sweep, spec: dict, where: str) -> Figure:
    if not isinstance(spec, dict) or spec.get("kind") not in FIGURE_KINDS:
        raise ConfigError(f"{where}.kind: expected one of {', '.join(FIGURE_KINDS)}, got "
                          f"{(spec or {}).get('kind') if isinstance(spec, dict) else spec!r}")
    kind = spec["kind"]
    number = spec.get("number")
    axis, hue = {}, None
    if kind in TREND_KINDS:
        if not sweep.parameters:
            raise ConfigError(f"{where}: a {kind!r} figure needs a sweep with parameters; "
                              f"sweep {sweep.name!r} has none (use {kind}_time)")
        dims = sweep.dims
        if len(dims) > 2:
            raise ConfigError(f"{where}: figures show sweeps of one or two dimensions, "
                              f"{sweep.name!r} has {len(dims)}")
        spec_axis = dict(spec.get("axis") or {})
        x = spec_axis.get("parameter", dims[-1])
        if x not in dims:
            raise ConfigError(f"{where}.axis.parameter: expected one of {', '.join(dims)}, got "
                              f"{x!r}")
        param = next(p for p in sweep.parameters if p.name == x)
        axis = {"parameter": x, "name": spec_axis.get("name", x),
                "long_name": spec_axis.get("long_name", param.long_name),
                "units": spec_axis.get("units", param.units),
                "scale": float(spec_axis.get("scale", 1.0)), "numeric": param.numeric}
        others = [d for d in dims if d != x]
        hue = others[0] if others else None
        if hue:
            axis["hue_long_name"] = next(p.long_name for p in sweep.parameters if p.name == hue)
        label = spec_axis.get("name", x if len(dims) == 1 else sweep.name)
        axis["name"] = label
    else:
        label = "time"
    stem = _KIND_STEM[kind].format(axis=label)
    name = spec.get("name") or (f"fig{number:02d}_{stem}" if number else stem)
    if not _NAME.match(name):
        raise ConfigError(f"{where}.name: expected a file stem of letters, digits, '_', '.', "
                          f"'+', '-', got {name!r}")
    shown = axis.get("long_name", "time")
    if hue:
        shown = f"{axis['hue_long_name']} and {shown}"
    title = _KIND_TITLE[kind].format(axis=shown)
    caption = spec.get("caption") or (
        _KIND_CAPTION[kind] + (f" Sweep {sweep.name!r}" + (f": {sweep.description}."
                                                           if sweep.description else ".")))
    return Figure(name=name, kind=kind, sweep=sweep.name, number=number, title=title,
                  caption=caption, axis=axis, hue=hue)


def load_study(path: str | Path, overrides: dict | None = None) -> Study:
    """Read a study configuration file (YAML); relative paths resolve from its directory.

    ``overrides`` is merged into the top level of the file's configuration.
    """
    config = read_settings(path)
    config = {**(config or {}), **(overrides or {})}
    return build_study(config, Path(path).parent)


# --------------------------------------------------------------------------------------------
# Provenance


SOURCE_PARTS = {
    "solver": None,  # everything except the post-processing modules below
    "study": ("study.py", "dataset.py"),
    "plotting": ("plotting.py", "study.py"),
    "report": ("report.py", "study.py", "templates"),
}
_POST = ("study.py", "plotting.py", "report.py", "templates")


def source_digest(part: str = "solver") -> str:
    """SHA-256 of the package's source files a stage depends on.

    ``solver``: the modules and data that compute a case (everything but study, plotting and
    report); ``study``, ``plotting``, ``report``: the modules of those stages. Workflow rules take
    it as a parameter, so that a change to the code reruns the results it made.
    """
    root = Path(__file__).parent
    if part not in SOURCE_PARTS:
        raise ValueError(f"part: expected one of {', '.join(SOURCE_PARTS)}, got {part!r}")
    files = sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts
                   and p.suffix in (".py", ".yaml", ".json", ".j2", ".html", ".css"))
    rel = [p.relative_to(root) for p in files]
    chosen = SOURCE_PARTS[part]
    if chosen is None:
        keep = [r for r in rel if r.parts[0] not in _POST]
    else:
        keep = [r for r in rel if r.parts[0] in chosen]
    h = hashlib.sha256()
    for r in keep:
        h.update(str(r).encode() + b"\0" + (root / r).read_bytes() + b"\0")
    return h.hexdigest()


def versions() -> dict[str, str]:
    """Versions of elastokin, Python and the libraries that made the results."""
    from importlib import metadata

    from . import __version__

    out = {"elastokin": __version__, "python": sys.version.split()[0]}
    for dist in ("numpy", "scipy", "xarray", "netCDF4", "pandas", "matplotlib", "seaborn",
                 "jinja2", "weasyprint", "snakemake", "joblib", "pyyaml", "jsonschema"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            pass
    return out


@contextlib.contextmanager
def logged(path: str | Path | None):
    """Send stdout and stderr to ``path`` (a job's log); an elastokin error is written there as
    one line ``elastokin: error: …`` before it is re-raised, any other error with its traceback."""
    if path is None:
        yield
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            yield
        except ElastokinError as exc:
            print(f"elastokin: error: {exc}", file=log)
            raise
        except BaseException:
            traceback.print_exc(file=log)
            raise


# --------------------------------------------------------------------------------------------
# Cases and sweeps


def run_case(settings: dict, output: str | Path) -> Path:
    """Simulate one case given its settings (plain data) and write its dataset to ``output``."""
    import time

    from . import run

    start = time.perf_counter()
    case = build_case(settings)
    ds = run(case, output)
    print(f"{case.name}: {ds.sizes['time'] - 1} steps, {ds.attrs['n_dof']} DOF, "
          f"{time.perf_counter() - start:.2f} s; max |displacement error| "
          f"{float(abs(ds.displacement_error.isel(component=slice(0, 3))).max()) * 1e6:.3f} um, "
          f"max equivalent stress {float(ds.peak_equivalent_stress.max()) / 1e6:.3f} MPa -> "
          f"{output}")
    return Path(output)


_CASE_ATTRS = {  # per-case attributes kept as coordinates along the sweep's dimensions
    "platform_mass_kg": ("kg", "platform mass"),
    "link_radius_m": ("m", "link radius"),
    "link_material": ("", "link material"),
    "platform_material": ("", "platform material"),
}


def combine_sweep(datasets, sweep: Sweep):
    """Concatenate the case datasets of ``sweep`` (in the order of ``sweep.cases``; datasets or
    paths) along its parameters.

    Each parameter becomes a coordinate with ``units`` and ``long_name``: a dimension coordinate
    of its own (``product``), or along the first parameter's dimension (``parameters`` varied
    together). The case names and the cases' platform mass, link radius and materials are
    coordinates along the same dimensions. No MultiIndex, so the result writes to netCDF.
    """
    import numpy as np
    import xarray as xr

    from .dataset import read_dataset

    datasets = [read_dataset(d) if isinstance(d, (str, Path)) else d for d in datasets]
    if len(datasets) != len(sweep.cases):
        raise ValueError(f"sweep {sweep.name!r}: expected {len(sweep.cases)} datasets, got "
                         f"{len(datasets)}")
    prepared = []
    for name, ds in zip(sweep.cases, datasets):
        extra = {"case": ((), name, {"long_name": "case name"})}
        for attr, (units, long_name) in _CASE_ATTRS.items():
            if attr in ds.attrs and attr not in sweep.keys:
                extra[attr] = ((), ds.attrs[attr], {"long_name": long_name,
                                                     **({"units": units} if units else {})})
        prepared.append(ds.assign_coords(extra))
    attrs = {"sweep": sweep.name, "sweep_description": sweep.description,
             "sweep_mode": sweep.mode, "sweep_parameters": json.dumps(sweep.keys),
             "base_case": BASE}
    if not sweep.parameters:
        out = prepared[0].copy()
        out.attrs.update(attrs)
        return out

    def coord(p: Parameter, values):
        meta = {"long_name": p.long_name, "case_key": p.key, **({"units": p.units}
                                                                  if p.units else {})}
        arr = np.asarray(values, dtype=float if p.numeric else str)
        return arr, meta

    if sweep.mode == "zip":
        dim = sweep.dims[0]
        out = xr.concat(prepared, dim=dim, join="outer", combine_attrs="drop_conflicts",
                        coords="different", compat="equals")
        for p in sweep.parameters:
            arr, meta = coord(p, p.values)
            out = out.assign_coords({p.name: (dim, arr, meta)})
    else:
        nested: Any = prepared
        for n in reversed(sweep.shape[1:]):
            nested = [nested[i:i + n] for i in range(0, len(nested), n)]
        out = xr.combine_nested(nested, concat_dim=list(sweep.dims), join="outer",
                                combine_attrs="drop_conflicts", coords="different",
                                compat="equals")
        for p in sweep.parameters:
            arr, meta = coord(p, p.values)
            out = out.assign_coords({p.name: (p.name, arr, meta)})
    for attr in ("created", "title", "case", "configuration", *_CASE_ATTRS):
        out.attrs.pop(attr, None)
    out.attrs.update(attrs)
    return out


# --------------------------------------------------------------------------------------------
# Trend indicators


INDICATOR_COLUMNS = ("sweep", "case", "quantity", "statistic", "limb", "value", "units")


def indicator_table(ds, sweep_name: str | None = None):
    """Trend indicators of a sweep dataset, one row per case, indicator (and limb).

    Indicators: ``mean``, ``max`` and ``rms`` over time of each error's translational magnitude
    (``displacement_error``, ``velocity_error``, ``acceleration_error``); ``mean`` and ``max``
    over time of each limb's largest ``equivalent_stress`` along its link; ``mean``, ``min`` and
    ``max`` over the modal instants of the ``first_natural_frequency``.

    Returns
    -------
    pandas.DataFrame
        Columns ``sweep, case, <one per sweep parameter>, quantity, statistic, limb, value,
        units``; ``limb`` is empty for quantities of the whole mechanism.
    """
    import numpy as np
    import pandas as pd
    import xarray as xr

    sweep_name = sweep_name or ds.attrs.get("sweep", "")
    keys = json.loads(ds.attrs.get("sweep_parameters", "{}"))
    reductions = []
    for quantity in ERROR_QUANTITIES:
        m = ds[f"{quantity}_magnitude"]
        units = m.attrs.get("units", "")
        reductions += [(quantity, "mean", m.mean("time"), units),
                       (quantity, "max", m.max("time"), units),
                       (quantity, "rms", np.sqrt((m ** 2).mean("time")), units)]
    s = ds["max_equivalent_stress"]
    reductions += [("equivalent_stress", "mean", s.mean("time"), "Pa"),
                   ("equivalent_stress", "max", s.max("time"), "Pa")]
    f1 = ds["natural_frequency"].sel(mode=1, drop=True)
    reductions += [("first_natural_frequency", stat, getattr(f1, stat)("modal_time"), "Hz")
                   for stat in ("mean", "min", "max")]
    shares = dynamic_share(ds)
    if shares is not None:
        reductions += [("velocity_error", "dynamic_share", shares[0], "1"),
                       ("acceleration_error", "dynamic_share", shares[1], "1")]

    # one row per case: its name, its parameter values and its properties
    dims = [d for d in keys if d in ds.dims]
    grid = xr.Dataset(coords={d: ds[d] for d in dims})
    columns = {"case": ds["case"] if "case" in ds.coords else xr.DataArray(BASE)}
    columns.update({c: ds[c] for c in keys if c not in dims})
    columns.update({c: ds[c] for c in _CASE_ATTRS if c in ds.coords and c not in keys})
    columns = {c: v.reset_coords(drop=True).broadcast_like(grid).values for c, v in columns.items()}
    lookup = []
    for idx in np.ndindex(*(ds.sizes[d] for d in dims)):
        row = {d: ds[d].values[i].item() for d, i in zip(dims, idx)}
        row.update({c: v[idx].item() for c, v in columns.items()})
        lookup.append(row)
    lookup = pd.DataFrame(lookup)

    frames = []
    for quantity, statistic, da in ((q, st, d) for q, st, d, _ in reductions):
        da = da.drop_vars([c for c in da.coords if c not in da.dims])
        df = (da.to_dataframe(name="value").reset_index() if da.ndim
              else pd.DataFrame({"value": [float(da)]}))
        df = df.merge(lookup, on=dims) if dims else df.assign(**lookup.iloc[0].to_dict())
        if "limb" not in df.columns:
            df["limb"] = ""
        df["quantity"], df["statistic"], df["sweep"] = quantity, statistic, sweep_name
        df["units"] = next(u for q, st, _, u in reductions if q == quantity and st == statistic)
        frames.append(df)
    table = pd.concat(frames, ignore_index=True)
    table["limb"] = table["limb"].astype(str)
    props = [c for c in _CASE_ATTRS if c in table.columns and c not in keys]
    return table[["sweep", "case", *keys, "quantity", "statistic", "limb", "value", "units",
                  *props]]


def dynamic_share(ds, trim: float = 0.05):
    """The vibrating share of the velocity and acceleration errors of each case.

    A case's displacement error is low-pass filtered at a quarter of its lowest first natural
    frequency (4th-order Butterworth, forwards and backwards) and differentiated: that is the
    quasi-static part, the slow change of the sag with the pose. The share is
    mean |error − quasi-static part| / mean |error| (translational magnitudes), away from the
    first and last ``trim`` of the trajectory: 0 for a purely quasi-static response, about 1 or
    more for vibration.

    Returns
    -------
    (xarray.DataArray, xarray.DataArray) or None
        The shares of the velocity and of the acceleration error, over the sweep's dimensions;
        None when the time step cannot resolve the cut-off frequency.
    """
    import numpy as np
    import xarray as xr
    from scipy.signal import butter, filtfilt

    t = ds["time"].values
    n = len(t)
    dt = float(t[1] - t[0]) if n > 1 else 0.0
    if n < 40:
        return None
    keep = slice(int(trim * n), n - int(trim * n))
    xyz = {"component": ["x", "y", "z"]}
    sweep_dims = [d for d in ds["natural_frequency"].dims if d not in ("modal_time", "mode")]
    f1 = ds["natural_frequency"].sel(mode=1).min("modal_time")
    errors = {q: ds[q].sel(xyz).transpose(*sweep_dims, "time", "component").values
              for q in ("displacement_error", "velocity_error", "acceleration_error")}
    shape = tuple(ds.sizes[d] for d in sweep_dims)
    shares = np.full((2, *shape), np.nan)
    for idx in np.ndindex(*shape):
        cutoff = float(f1.values[idx]) / 4
        if not cutoff < 0.25 / dt:
            return None
        b, a = butter(4, cutoff * 2 * dt)
        quasi_v = np.gradient(filtfilt(b, a, errors["displacement_error"][idx], axis=0), dt,
                              axis=0)
        quasi = (quasi_v, np.gradient(quasi_v, dt, axis=0))
        for k, q in enumerate(("velocity_error", "acceleration_error")):
            e = errors[q][idx]
            den = np.linalg.norm(e, axis=-1)[keep].mean()
            if den > 0:
                shares[(k, *idx)] = np.linalg.norm(e - quasi[k], axis=-1)[keep].mean() / den
    coords = {d: ds[d] for d in sweep_dims if d in ds.coords}
    return tuple(xr.DataArray(shares[k], dims=sweep_dims, coords=coords, attrs={"units": "1"})
                 for k in range(2))


def read_table(path):
    """Read an indicator table (CSV) written by the workflow."""
    import pandas as pd

    table = pd.read_csv(path, keep_default_na=False, na_values=[""],
                        dtype={"limb": str, "case": str, "sweep": str})
    table["limb"] = table["limb"].fillna("")
    return table


def write_table(table, path) -> Path:
    """Write a table to CSV atomically."""
    return atomic_write(path, lambda tmp: table.to_csv(tmp, index=False, na_rep=""))


def select(table, sweep: str | None, quantity: str, statistic: str, limb: str = ""):
    """Rows of ``table`` for one indicator of one sweep (``sweep=None``: the base case)."""
    t = table
    if sweep is None:
        t = t[t["case"] == BASE].drop_duplicates(["quantity", "statistic", "limb"])
    else:
        t = t[t["sweep"] == sweep]
    t = t[(t["quantity"] == quantity) & (t["statistic"] == statistic)]
    if limb != "*":
        t = t[t["limb"].fillna("").astype(str) == str(limb)]
    return t


# --------------------------------------------------------------------------------------------
# Quantities for humans


_PREFIXES = [(1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"),
             (1e-9, "n")]


def si_scale(value: float, units: str) -> tuple[float, str]:
    """The factor and prefixed units that show ``value`` (in ``units``) between 1 and 1000.

    >>> si_scale(2.5e-5, "m")
    (1000000.0, 'µm')
    >>> si_scale(5.8e6, "Pa")
    (1e-06, 'MPa')
    """
    if not units or units == "1" or not math.isfinite(value) or value == 0:
        return 1.0, units
    for factor, prefix in _PREFIXES:
        if abs(value) >= factor * 0.9999:
            return 1.0 / factor, prefix + units
    return 1e9, "n" + units


def format_quantity(value: float, units: str, digits: int = 3) -> str:
    """``value`` in ``units`` with an SI prefix: ``format_quantity(2.5e-5, "m") == '25 µm'``."""
    if value is None or not math.isfinite(value):
        return "n/a"
    factor, shown = si_scale(value, units)
    return f"{value * factor:.{digits}g} {shown}".strip().replace("^2", "²")


# --------------------------------------------------------------------------------------------
# Claims


@dataclass(frozen=True)
class Check:
    """One testable statement about the indicator table.

    ``test``:

    * ``trend``: ``quantity.statistic`` vs the swept parameter is ``expect`` (rising, falling,
      flat), the sign of a least-squares slope, flat when the fitted change over the sweep is
      below ``flat_tolerance`` of the mean; for ``limb='each'``, every limb.
    * ``argmax`` / ``argmin``: the case with the largest / smallest indicator has the parameter
      values ``expect`` (``{dotted key: value}``, a subset).
    * ``largest_limb``: the limb ``expect`` has the largest indicator (in every case of the sweep).
    * ``value``: the base case's indicator is within ``stress_tolerance`` of ``expect``.
    * ``spread``: the indicator's spread over the sweep, (max − min) / mean, is below
      ``little_influence`` (for every limb).
    * ``varies``: the base case's range along the path, (max − min) / mean, is above
      ``pose_variation``.

    ``parameters``: the dotted keys the sweep varies (``()``: the base case along its path).
    """

    text: str
    test: Literal["trend", "argmax", "argmin", "largest_limb", "value", "spread", "varies"]
    parameters: tuple[str, ...]
    quantity: str
    statistic: str
    expect: Any
    limb: str = ""


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims: its statement, figure and the checks that test it; ``reason``
    derives the physical reason from the measured table when the claim is not reproduced."""

    number: int
    figure: int
    statement: str
    checks: tuple[Check, ...]
    reason: Callable | None = None


@dataclass(frozen=True)
class CheckResult:
    check: Check
    passed: bool | None  # None: not tested (the study has no such sweep)
    measured: str
    numbers: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: Verdict
    checks: tuple[CheckResult, ...]
    reason: str = ""

    def as_dict(self) -> dict:
        return {"number": self.claim.number, "figure": self.claim.figure,
                "statement": self.claim.statement, "verdict": self.verdict,
                "reason": self.reason,
                "checks": [{"text": c.check.text, "passed": c.passed, "measured": c.measured,
                            "numbers": c.numbers} for c in self.checks]}


def trend(x, y, flat_tolerance: float = 0.01) -> dict:
    """Direction of ``y`` as ``x`` grows: the sign of the least-squares slope, ``flat`` when the
    fitted change over the range of ``x`` is below ``flat_tolerance`` × mean |y|.

    >>> trend([1, 2, 3], [1.0, 2.0, 3.5])["direction"]
    'rising'
    >>> trend([1, 2, 3], [5.0, 5.001, 5.0])["direction"]
    'flat'
    """
    import numpy as np
    from scipy.stats import spearmanr

    x, y = np.asarray(x, float), np.asarray(y, float)
    order = np.argsort(x)
    x, y = x[order], y[order]
    slope = np.polyfit(x, y, 1)[0] if len(x) > 1 else 0.0
    scale = np.mean(np.abs(y))
    relative = slope * (x[-1] - x[0]) / scale if scale > 0 else 0.0
    direction = "flat" if abs(relative) < flat_tolerance else ("rising" if relative > 0
                                                                  else "falling")
    rho = float(spearmanr(x, y)[0]) if len(x) > 2 and np.ptp(y) > 0 else float("nan")
    return {"direction": direction, "relative_change": float(relative), "spearman": rho,
            "slope": float(slope), "first": float(y[0]), "last": float(y[-1]),
            "x_first": float(x[0]), "x_last": float(x[-1])}


def _find_sweep(parameters: tuple[str, ...], sweep_parameters: dict) -> str | None:
    """The first sweep that varies exactly the keys ``parameters``."""
    for name, keys in sweep_parameters.items():
        if set(keys.values()) == set(parameters) and (parameters or not keys):
            return name
    return None


def _label(quantity: str, statistic: str, limb: str = "") -> str:
    q = quantity.replace("_", " ")
    s = {"mean": "mean", "max": "max", "rms": "RMS", "min": "min"}[statistic]
    return f"{s} {q}" + (f" of limb {limb}" if limb else "")


def _evaluate_check(check: Check, table, sweep_parameters: dict, options: dict) -> CheckResult:
    import numpy as np

    if check.parameters:
        sweep = _find_sweep(check.parameters, sweep_parameters)
        if sweep is None:
            return CheckResult(check, None, f"not tested: the study has no sweep over "
                                            f"{', '.join(check.parameters)}")
        keys = sweep_parameters[sweep]
    else:
        sweep, keys = None, {}
    if check.test == "largest_limb" or check.limb == "each" or check.test == "spread":
        limb = "*"
    else:
        limb = check.limb
    rows = select(table, sweep, check.quantity, check.statistic, limb)
    if rows.empty:
        return CheckResult(check, None, f"not tested: no {_label(check.quantity, check.statistic)}"
                                        " in the indicator table")
    units = rows["units"].iloc[0]
    fmt = lambda v: format_quantity(v, units)
    where = f" (sweep {sweep!r})" if sweep else " (base case)"

    if check.test == "trend":
        (dim, key), = [(d, k) for d, k in keys.items() if k == check.parameters[0]]
        limbs = sorted(rows["limb"].unique()) if check.limb == "each" else [check.limb]
        parts, ok, numbers = [], True, {}
        for lb in limbs:
            r = rows[rows["limb"] == lb] if check.limb == "each" else rows
            t = trend(r[dim].astype(float), r["value"], options["flat_tolerance"])
            numbers[lb or "all"] = t
            ok &= t["direction"] == check.expect
            change = t["last"] / t["first"] - 1 if t["first"] else float("nan")
            parts.append(f"{'limb ' + lb + ': ' if lb else ''}{fmt(t['first'])} → "
                         f"{fmt(t['last'])} ({change:+.0%}; Spearman ρ = {t['spearman']:.2f})"
                         f": {t['direction']}")
        first = numbers[next(iter(numbers))]
        measured = (f"{_label(check.quantity, check.statistic)} as {key} goes "
                    f"{first['x_first']:g} → {first['x_last']:g}: " + "; ".join(parts))
        return CheckResult(check, bool(ok), measured, numbers)

    if check.test in ("argmax", "argmin"):
        i = rows["value"].idxmax() if check.test == "argmax" else rows["value"].idxmin()
        found = {key: rows.at[i, dim] for dim, key in keys.items()}
        ok = all(str(found.get(k)) == str(v) for k, v in check.expect.items())
        desc = ", ".join(f"{k.split('.')[-1]} {v}" for k, v in found.items())
        other = rows["value"].min() if check.test == "argmax" else rows["value"].max()
        measured = (f"{'largest' if check.test == 'argmax' else 'smallest'} "
                    f"{_label(check.quantity, check.statistic)}: {fmt(rows.at[i, 'value'])} with "
                    f"{desc} ({'smallest' if check.test == 'argmax' else 'largest'} "
                    f"{fmt(other)})")
        return CheckResult(check, bool(ok), measured, {"case": rows.at[i, "case"], **found,
                                                       "value": float(rows.at[i, "value"])})

    if check.test == "largest_limb":
        winners = rows.loc[rows.groupby("case")["value"].idxmax()]
        ok = bool((winners["limb"] == str(check.expect)).all())
        counts = winners["limb"].value_counts()
        top = winners.sort_values("value").iloc[-1]
        base = winners[winners["case"] == BASE] if (winners["case"] == BASE).any() else \
            winners.iloc[[0]]
        b = base.iloc[0]
        ranking = rows[rows["case"] == b["case"]].sort_values("value", ascending=False)
        measured = (f"largest {_label(check.quantity, check.statistic)} on limb "
                    f"{', '.join(f'{lb} ({n} of {len(winners)} cases)' for lb, n in counts.items())}"
                    f"; case {b['case']!r}: " + ", ".join(f"limb {r.limb} {fmt(r.value)}"
                                                            for r in ranking.itertuples()))
        return CheckResult(check, ok, measured, {"largest_limb": dict(counts),
                                                 "max": float(top["value"])})

    if check.test == "value":
        value = float(rows["value"].iloc[0])
        target = options["stress_reference"] if check.expect is None else check.expect
        rel = value / target - 1
        ok = abs(rel) <= options["stress_tolerance"]
        measured = (f"{_label(check.quantity, check.statistic, check.limb)}{where}: {fmt(value)}"
                    f" vs the paper's {fmt(target)} ({rel:+.0%}; tolerance "
                    f"±{options['stress_tolerance']:.0%})")
        return CheckResult(check, bool(ok), measured, {"value": value, "relative": rel})

    if check.test == "spread":
        spreads = {}
        for lb, r in rows.groupby("limb"):
            v = r["value"].to_numpy(float)
            spreads[lb] = float(np.ptp(v) / np.mean(np.abs(v)))
        worst = max(spreads, key=spreads.get)
        ok = spreads[worst] < options["little_influence"]
        measured = (f"spread (max − min)/mean of {_label(check.quantity, check.statistic)} over "
                    f"{len(rows) // max(len(spreads), 1)} cases: "
                    + ", ".join(f"{'limb ' + lb if lb else 'all'} {s:.0%}"
                                for lb, s in spreads.items())
                    + f" (threshold {options['little_influence']:.0%})")
        return CheckResult(check, bool(ok), measured, {"spread": spreads})

    if check.test == "varies":
        stats = {s: float(select(table, sweep, check.quantity, s, check.limb)["value"].iloc[0])
                 for s in ("min", "max", "mean")}
        rel = (stats["max"] - stats["min"]) / stats["mean"]
        ok = rel > options["pose_variation"]
        measured = (f"{check.quantity.replace('_', ' ')} along the path{where}: "
                    f"{fmt(stats['min'])} to {fmt(stats['max'])} ({rel:.1%} of its mean "
                    f"{fmt(stats['mean'])}; threshold {options['pose_variation']:.0%})")
        return CheckResult(check, bool(ok), measured, {**stats, "relative_range": rel})
    raise ValueError(f"check.test: unknown test {check.test!r}")


def evaluate_claims(table, sweep_parameters: dict[str, dict[str, str]],
                    options: dict | None = None, claims=None) -> list[ClaimResult]:
    """Test each claim against the indicator table.

    Parameters
    ----------
    table
        The indicator table (:func:`indicator_table` of every sweep, concatenated).
    sweep_parameters
        ``{sweep: {dimension: dotted key}}``; a check finds its sweep by the keys it varies.
    options
        Thresholds, :data:`DEFAULT_CLAIM_OPTIONS` by default.
    claims
        The claims, :data:`PAPER_CLAIMS` by default.

    Returns
    -------
    list of ClaimResult
        ``reproduced`` when every check passes, ``not reproduced`` when one fails (with the
        physical reason derived from the measurements), ``not tested`` when the study lacks the
        sweep a check needs.
    """
    options = {**DEFAULT_CLAIM_OPTIONS, **(options or {})}
    results = []
    for claim in PAPER_CLAIMS if claims is None else claims:
        checks = tuple(_evaluate_check(c, table, sweep_parameters, options) for c in claim.checks)
        if any(c.passed is False for c in checks):
            verdict = "not reproduced"
        elif any(c.passed is None for c in checks):
            verdict = "not tested"
        else:
            verdict = "reproduced"
        reason = ""
        if verdict == "not reproduced" and claim.reason is not None:
            try:
                reason = claim.reason(table, sweep_parameters, checks)
            except (KeyError, IndexError, ValueError, ZeroDivisionError) as exc:
                reason = f"(the reason could not be derived from this table: {exc})"
        results.append(ClaimResult(claim, verdict, checks, reason))
    return results


def write_claims(results: list[ClaimResult], json_path, csv_path=None) -> Path:
    """Write claim results as JSON (what the report reads) and, optionally, a CSV table."""
    text = json.dumps([r.as_dict() for r in results], indent=1, default=_json_default,
                      ensure_ascii=False)
    path = atomic_write(json_path, lambda tmp: Path(tmp).write_text(text))
    if csv_path is not None:
        write_table(claims_frame(results), csv_path)
    return path


def _json_default(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def claims_frame(results: list[ClaimResult]):
    """The claim results as a table: one row per check."""
    import pandas as pd

    rows = []
    for r in results:
        for c in r.checks:
            rows.append({"claim": r.claim.number, "figure": r.claim.figure,
                         "statement": r.claim.statement, "verdict": r.verdict,
                         "check": c.check.text,
                         "check_passed": "" if c.passed is None else c.passed,
                         "measured": c.measured, "reason": r.reason})
    return pd.DataFrame(rows)


_MASS, _RADIUS = ("platform.mass",), ("section.radius",)
_MATERIALS = ("materials.platform", "materials.links")


# Physical reasons, derived from the measured table -------------------------------------------
# Each takes (table, sweep_parameters, check results) and returns the text; it states what was
# measured and the mechanism that explains it.


def _an(word: str) -> str:
    return ("an " if str(word)[:1].lower() in "aeiou" else "a ") + str(word)


def _sweep_dims(sweep_parameters, keys: tuple[str, ...]):
    name = _find_sweep(keys, sweep_parameters)
    dims = [next(d for d, k in sweep_parameters[name].items() if k == key) for key in keys]
    return name, dims


def _change(table, sweep, dim, quantity, statistic, limb="") -> float:
    r = select(table, sweep, quantity, statistic, limb).sort_values(dim)
    return float(r["value"].iloc[-1] / r["value"].iloc[0] - 1)


def _failed(checks) -> list[CheckResult]:
    return [c for c in checks if c.passed is False]


def _quasi_static_note(table) -> str:
    """Why the errors follow the static sag: the base case's numbers."""
    mean = select(table, None, "displacement_error", "mean")["value"].iloc[0]
    mx = select(table, None, "displacement_error", "max")["value"].iloc[0]
    f1 = select(table, None, "first_natural_frequency", "min")["value"].iloc[0]
    text = (f"In the base case the displacement error stays within {(mx - mean) / mean:.0%} of "
            f"its mean ({format_quantity(mean, 'm')})")
    v = select(table, None, "velocity_error", "dynamic_share")
    a = select(table, None, "acceleration_error", "dynamic_share")
    if len(v) and len(a):
        text += (f", and only {v['value'].iloc[0]:.1%} of the velocity error and "
                 f"{a['value'].iloc[0]:.0%} of the acceleration error is vibration above "
                 f"{f1 / 4:.0f} Hz (a quarter of the first natural frequency, at least "
                 f"{f1:.0f} Hz)")
    if len(v) and v["value"].iloc[0] > 0.1:
        return text + ": the response vibrates, beyond the static sag under gravity."
    return (text + ": the motion along the path is too slow to excite the structure, so the "
            "errors are the static sag under gravity and its rates of change as the pose "
            "changes.")


def _reason_mass_errors(table, sp, checks):
    sweep, (dim,) = _sweep_dims(sp, ("platform.mass",))
    masses = select(table, sweep, "displacement_error", "mean")[dim].astype(float)
    rel = {q: _change(table, sweep, dim, q, "mean") for q in ERROR_QUANTITIES}
    return (f"As the platform mass grows by {masses.max() / masses.min() - 1:.0%}, the mean "
            f"displacement, velocity and acceleration errors grow alike, by "
            f"{rel['displacement_error']:+.0%}, {rel['velocity_error']:+.0%} and "
            f"{rel['acceleration_error']:+.0%}. " + _quasi_static_note(table) +
            " All three scale with the weight the links carry. The paper's explanation (a "
            "heavier platform absorbs vibration energy and damps the fluctuations) needs a "
            "vibration-dominated response, which this trajectory does not produce.")


def _reason_radius_errors(table, sp, checks):
    sweep, (dim,) = _sweep_dims(sp, ("section.radius",))
    rel = {q: _change(table, sweep, dim, q, "mean") for q in ERROR_QUANTITIES}
    return (f"Over the radius sweep the mean displacement, velocity and acceleration errors "
            f"change alike, by {rel['displacement_error']:+.0%}, {rel['velocity_error']:+.0%} "
            f"and {rel['acceleration_error']:+.0%}. " + _quasi_static_note(table) +
            " A thicker link is stiffer (axial stiffness ∝ r², bending stiffness ∝ r⁴) under the "
            "same platform weight, so the sag and its rates fall together; the acceleration "
            "error has no reason to grow with the radius in a quasi-static response.")


def _youngs(name: str) -> float | None:
    from .materials import builtin_materials

    m = builtin_materials().get(str(name))
    return m.youngs_modulus if m else None


def _materials_frame(table, sp, quantity, statistic, limb=""):
    sweep, (pdim, ldim) = _sweep_dims(sp, _MATERIALS)
    r = select(table, sweep, quantity, statistic, limb).copy()
    return r, pdim, ldim


def _platform_masses(r, pdim) -> dict:
    if "platform_mass_kg" not in r.columns:
        return {}
    return r.groupby(pdim)["platform_mass_kg"].first().astype(float).to_dict()


def _describe_means(r, dim, units, masses=None, what="") -> str:
    means = r.groupby(dim)["value"].mean().sort_values()
    parts = []
    for k, v in means.items():
        extra = f", {masses[k]:.1f} kg" if masses and k in masses else ""
        parts.append(f"{format_quantity(v, units)} ({k}{what}{extra})")
    return ", ".join(parts)


def _reason_materials_errors(table, sp, checks):
    r, pdim, ldim = _materials_frame(table, sp, "displacement_error", "mean")
    acc, _, _ = _materials_frame(table, sp, "acceleration_error", "mean")
    masses = _platform_masses(r, pdim)
    moduli = {k: _youngs(k) for k in r[ldim].unique()}
    e_text = ""
    if all(moduli.values()):
        e_text = (", the order of their Young's modulus (" +
                  ", ".join(f"{k} {v / 1e9:.0f} GPa" for k, v in
                            sorted(moduli.items(), key=lambda kv: -kv[1])) + ")")
    failed = {c.check.text for c in _failed(checks)}
    parts = []
    if any("displacement" in t for t in failed):
        top = r.loc[r["value"].idxmax()]
        al = r[(r[pdim] == "aluminium") & (r[ldim] == "aluminium")]
        parts.append(
            f"The largest mean displacement error, {format_quantity(top['value'], 'm')}, comes "
            f"with {_an(top[pdim])} platform on {top[ldim]} links"
            + (f", not with aluminium on aluminium ({format_quantity(al['value'].iloc[0], 'm')})"
               if len(al) else "") +
            ". The platform's geometry is fixed, so its material sets its mass; averaged over "
            "the link materials the error is " + _describe_means(r, pdim, "m", masses,
                                                                 " platform") +
            ": the sag follows the platform's weight"
            + (f", and the {min(masses, key=masses.get)} platform is the lightest" if masses
               else "") + ". Averaged over the platform materials it is "
            + _describe_means(r, ldim, "m", None, " links") + e_text + ".")
    if any("acceleration" in t for t in failed):
        low = acc.loc[acc["value"].idxmin()]
        share, _, _ = _materials_frame(table, sp, "acceleration_error", "dynamic_share")
        text = (f"The mean acceleration error is smallest with {_an(low[pdim])} platform on "
                f"{low[ldim]} links ({format_quantity(low['value'], 'm/s^2')}); averaged over the "
                "platform materials it is " + _describe_means(acc, ldim, "m/s^2", None, " links")
                + e_text + ".")
        if len(share):
            lo, hi = share.loc[share["value"].idxmin()], share.loc[share["value"].idxmax()]
            text += (f" Its vibrating share (above a quarter of the first natural frequency) "
                     f"goes from {lo['value']:.0%} ({lo[pdim]} platform, {lo[ldim]} links) to "
                     f"{hi['value']:.0%} ({hi[pdim]} platform, {hi[ldim]} links): whether it is "
                     "the rate of the sag or a vibration of the platform on its links, it "
                     "grows with the platform's weight and the links' compliance, so the "
                     "stiffest links give the smallest"
                     + (", and copper links, less stiff than steel, cannot." if
                        (moduli.get("copper") or 0) < (moduli.get("steel") or 0) else "."))
        parts.append(text)
    return " ".join(parts) or _reason_measured(table, sp, checks)


def _reason_materials_stress(table, sp, checks):
    r, pdim, _ = _materials_frame(table, sp, "equivalent_stress", "mean", "1")
    masses = _platform_masses(r, pdim)
    by_link = r.groupby(pdim)["value"].agg(lambda v: v.max() / v.min() - 1)
    return (f"At a fixed platform material the link material changes the mean stress of limb 1 "
            f"by at most {by_link.max():.0%} (a statically loaded frame of one material shares "
            f"its load independently of the modulus; only the links' own weight changes), but "
            f"the platform material changes it by a factor of "
            f"{r.groupby(pdim)['value'].mean().max() / r.groupby(pdim)['value'].mean().min():.1f}"
            f": averaged over the link materials it is "
            + _describe_means(r, pdim, "Pa", masses, " platform") +
            ". With the platform's geometry fixed its mass scales with its density, and the "
            "stress is carried by that weight. The paper's 'little influence' describes the "
            f"link material (at most {by_link.max():.0%}), not the platform material.")


def _reason_materials_frequency(table, sp, checks):
    import numpy as np
    from scipy.stats import spearmanr

    r, pdim, ldim = _materials_frame(table, sp, "first_natural_frequency", "mean")
    hi, lo = r.loc[r["value"].idxmax()], r.loc[r["value"].idxmin()]
    ss = r[(r[pdim] == "steel") & (r[ldim] == "steel")]
    text = (f"The highest mean first natural frequency, {hi['value']:.1f} Hz, comes with "
            f"{_an(hi[pdim])} platform on {hi[ldim]} links"
            + (f" (steel on steel: {ss['value'].iloc[0]:.1f} Hz)" if len(ss) else "") +
            f", the lowest, {lo['value']:.1f} Hz, with {_an(lo[pdim])} platform on {lo[ldim]} "
            "links. The first mode is the rigid platform on the link springs, f1 ∝ √(k/m): the "
            "links' Young's modulus sets k and the platform, whose mass scales with its density "
            "at fixed geometry, sets m.")
    moduli = r[ldim].map(_youngs)
    if "platform_mass_kg" in r.columns and moduli.notna().all():
        proxy = np.sqrt(moduli.astype(float) / r["platform_mass_kg"].astype(float))
        rho = spearmanr(proxy, r["value"])[0]
        text += (f" Over the nine combinations f1 ranks with √(E_link / m_platform) (Spearman "
                 f"ρ = {rho:.2f}); a steel platform is "
                 f"{r[r[pdim] == 'steel']['platform_mass_kg'].iloc[0] / r[r[pdim] == 'aluminium']['platform_mass_kg'].iloc[0]:.1f}"
                 " times heavier than the aluminium one, so steel on steel is not the stiffest "
                 "per unit mass, and the lowest frequency pairs the heaviest platform with the "
                 "most compliant links."
                 if (r[pdim] == "steel").any() and (r[pdim] == "aluminium").any() else "")
    return text


def _reason_measured(table, sp, checks):
    """The fallback: the measurements that contradict the claim."""
    return "Measured: " + "; ".join(c.measured for c in _failed(checks)) + "."



PAPER_CLAIMS: tuple[Claim, ...] = (
    Claim(1, 3, "Platform mass ↑: |displacement error| ↑, mean velocity and acceleration "
                "error ↓", (
        Check("|displacement error| rises with the platform mass", "trend", _MASS,
              "displacement_error", "mean", "rising"),
        Check("mean velocity error falls with the platform mass", "trend", _MASS,
              "velocity_error", "mean", "falling"),
        Check("mean acceleration error falls with the platform mass", "trend", _MASS,
              "acceleration_error", "mean", "falling"),
    ), _reason_mass_errors),
    Claim(2, 4, "Link radius ↑: |displacement error| and velocity error ↓, mean acceleration "
                "error ↑", (
        Check("|displacement error| falls with the link radius", "trend", _RADIUS,
              "displacement_error", "mean", "falling"),
        Check("mean velocity error falls with the link radius", "trend", _RADIUS,
              "velocity_error", "mean", "falling"),
        Check("mean acceleration error rises with the link radius", "trend", _RADIUS,
              "acceleration_error", "mean", "rising"),
    ), _reason_radius_errors),
    Claim(3, 5, "Materials: largest displacement error with aluminium platform and links, "
                "smallest with steel links; largest acceleration error with aluminium links, "
                "smallest with copper links", (
        Check("largest mean displacement error: aluminium platform and links", "argmax",
              _MATERIALS, "displacement_error", "mean",
              {"materials.platform": "aluminium", "materials.links": "aluminium"}),
        Check("smallest mean displacement error: steel links", "argmin", _MATERIALS,
              "displacement_error", "mean", {"materials.links": "steel"}),
        Check("largest mean acceleration error: aluminium links", "argmax", _MATERIALS,
              "acceleration_error", "mean", {"materials.links": "aluminium"}),
        Check("smallest mean acceleration error: copper links", "argmin", _MATERIALS,
              "acceleration_error", "mean", {"materials.links": "copper"}),
    ), _reason_materials_errors),
    Claim(4, 6, "The maximum equivalent stress is on limb 1, about 6 MPa on the reference "
                "trajectory", (
        Check("largest maximum equivalent stress on limb 1", "largest_limb", (),
              "equivalent_stress", "max", "1"),
        Check("maximum equivalent stress of limb 1 about 6 MPa", "value", (),
              "equivalent_stress", "max", None, limb="1"),
    ), _reason_measured),
    Claim(5, 7, "Platform mass ↓: mean equivalent stress ↓", (
        Check("mean equivalent stress of each limb rises with the platform mass", "trend", _MASS,
              "equivalent_stress", "mean", "rising", limb="each"),
    ), _reason_measured),
    Claim(6, 8, "Link cross-section ↑: mean equivalent stress of each limb ↓; limb 1 carries "
                "the largest", (
        Check("mean equivalent stress of each limb falls with the link radius", "trend", _RADIUS,
              "equivalent_stress", "mean", "falling", limb="each"),
        Check("limb 1 has the largest mean equivalent stress at every radius", "largest_limb",
              _RADIUS, "equivalent_stress", "mean", "1"),
    ), _reason_measured),
    Claim(7, 9, "Materials have little influence on the equivalent stress", (
        Check("mean equivalent stress of each limb varies little over the material "
              "combinations", "spread", _MATERIALS, "equivalent_stress", "mean", None),
    ), _reason_materials_stress),
    Claim(8, 10, "The natural frequency varies with the pose along the trajectory", (
        Check("first natural frequency changes along the path", "varies", (),
              "first_natural_frequency", "mean", None),
    ), _reason_measured),
    Claim(9, 11, "Platform mass ↑: first natural frequency ↓", (
        Check("mean first natural frequency falls with the platform mass", "trend", _MASS,
              "first_natural_frequency", "mean", "falling"),
    ), _reason_measured),
    Claim(10, 12, "Materials: highest natural frequency with steel platform and links, lowest "
                  "with copper links", (
        Check("highest mean first natural frequency: steel platform and links", "argmax",
              _MATERIALS, "first_natural_frequency", "mean",
              {"materials.platform": "steel", "materials.links": "steel"}),
        Check("lowest mean first natural frequency: copper links", "argmin", _MATERIALS,
              "first_natural_frequency", "mean", {"materials.links": "copper"}),
    ), _reason_materials_frequency),
    Claim(11, 13, "Link radius ↑: first natural frequency ↑", (
        Check("mean first natural frequency rises with the link radius", "trend", _RADIUS,
              "first_natural_frequency", "mean", "rising"),
    ), _reason_measured),
)
"""The source paper's eleven claims (DESIGN §8) as checks on the indicator table."""


# --------------------------------------------------------------------------------------------
# The whole study from the Python API


def run_study(config: str | Path | dict, results: str | Path = "results", n_jobs: int = 1, *,
              config_dir: str | Path | None = None, figures: bool = True, report: bool = True,
              overwrite: bool = False) -> dict[str, Any]:
    """Run a study without Snakemake: every case (in parallel with joblib), every sweep, the
    indicator table, the claims and, optionally, the figures and the report.

    Parameters
    ----------
    config
        A study configuration file, or its contents (then ``config_dir`` resolves its paths).
    results
        The results directory (the workflow's layout: ``cases/``, ``sweeps/``, ``tables/``,
        ``figures/``, ``report/``).
    n_jobs
        Cases simulated at once (joblib processes).
    overwrite
        Recompute cases whose dataset already exists.

    Returns
    -------
    dict
        ``study``, ``claims`` (list of :class:`ClaimResult`) and the paths written.
    """
    from joblib import Parallel, delayed

    from .dataset import write_dataset

    if isinstance(config, dict):
        study = build_study(config, config_dir or ".")
    else:
        study = load_study(config)
    results = Path(results)
    paths = {name: results / "cases" / f"{name}.nc" for name in study.cases}
    todo = [n for n in study.cases if overwrite or not paths[n].exists()]
    Parallel(n_jobs=n_jobs)(delayed(run_case)(study.case_settings(n), paths[n]) for n in todo)

    import pandas as pd

    sweep_paths, tables = {}, []
    for name, sweep in study.sweeps.items():
        ds = combine_sweep([paths[c] for c in sweep.cases], sweep)
        sweep_paths[name] = write_dataset(ds, results / "sweeps" / f"{name}.nc")
        table = indicator_table(ds, name)
        write_table(table, results / "tables" / "indicators" / f"{name}.csv")
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table_path = write_table(table, results / "tables" / "indicators.csv")
    claims = evaluate_claims(table, study.sweep_parameters(), study.claim_options)
    claims_path = write_claims(claims, results / "tables" / "claims.json",
                               results / "tables" / "claims.csv")
    out = {"study": study, "claims": claims, "cases": paths, "sweeps": sweep_paths,
           "indicators": table_path, "claims_table": claims_path}
    if figures or report:
        from . import plotting

        figure_paths = {}
        for name, fig in study.figures.items():
            png, svg = (results / "figures" / f"{name}.{ext}" for ext in ("png", "svg"))
            plotting.draw_figure(fig, sweep_paths[fig.sweep],
                                 results / "tables" / "indicators" / f"{fig.sweep}.csv", png, svg)
            figure_paths[name] = png
        out["figures"] = figure_paths
    if report:
        from . import report as report_module

        out["report"] = report_module.write_report(
            study_meta(study), paths[BASE], table_path, claims, out["figures"],
            results / "report" / "report.html", results / "report" / "report.pdf")
    return out


def study_meta(study: Study) -> dict:
    """What the report needs to know about the study (plain data)."""
    return {
        "title": study.report["title"],
        "digest": study.digest(),
        "base_case_file": Path(study.base_case_file).name,
        "overrides": study.config.get("overrides") or {},
        "claim_options": study.claim_options,
        "sweeps": {name: {"description": s.description, "mode": s.mode,
                          "parameters": [{"key": p.key, "name": p.name, "values": list(p.values),
                                          "units": p.units, "long_name": p.long_name}
                                         for p in s.parameters],
                          "cases": list(s.cases)} for name, s in study.sweeps.items()},
        "figures": {name: {"kind": f.kind, "sweep": f.sweep, "number": f.number,
                           "title": f.title, "caption": f.caption}
                    for name, f in study.figures.items()},
        "sweep_parameters": study.sweep_parameters(),
        "n_cases": len(study.cases),
    }
