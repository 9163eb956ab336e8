"""The sweeps of a study and the cases they need: a sweep's parameters, its points, and the
case of each point, named from what it changes with respect to the study's base case (so a
case that several sweeps, or several readings of the paper, contain is one case)."""

from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass
from typing import Any, Literal

from ..errors import ConfigError, WorkspaceError
from ..model.config import build_case, case_schema
from ..model.motion import check_motion
from ..model.schema import valid_at
from ..model.settings import apply_overrides
from ..quantities import CASE_DIMENSIONS
from .names import _MISSING, BASE, _get, _override, case_name, format_value


@dataclass(frozen=True)
class Parameter:
    """One swept case key: ``key`` (dotted), the dimension ``name`` and the ``values``."""

    key: str
    name: str
    values: tuple
    units: str = ""
    long_name: str = ""
    also: tuple[str, ...] = ()
    """More dotted keys that take the same values (not dimensions of their own)."""

    @property
    def numeric(self) -> bool:
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in self.values)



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
    reading: str = ""
    """The reading of the paper the sweep belongs to (``""``: the study's own sweeps)."""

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
            combos = [tuple(p.values[i] for p in self.parameters) for i in range(self.shape[0])]
        else:
            combos = list(itertools.product(*(p.values for p in self.parameters)))
        return [{key: v for p, v in zip(self.parameters, combo) for key in (p.key, *p.also)}
                for combo in combos]

    @property
    def keys(self) -> dict[str, str]:
        """``{dimension or coordinate name: dotted case key}``."""
        return {p.name: p.key for p in self.parameters}

    def as_dict(self) -> dict:
        """Plain data (what a workflow rule passes to its script); see :meth:`from_dict`."""
        return {"name": self.name, "mode": self.mode, "description": self.description,
                "cases": list(self.cases), "reading": self.reading,
                "parameters": [{"key": p.key, "name": p.name, "values": list(p.values),
                                "units": p.units, "long_name": p.long_name,
                                "also": list(p.also)}
                               for p in self.parameters]}

    @classmethod
    def from_dict(cls, data: dict) -> Sweep:
        return cls(name=data["name"], mode=data["mode"], description=data.get("description", ""),
                   cases=tuple(data["cases"]), reading=data.get("reading", ""),
                   parameters=tuple(Parameter(**{**p, "values": tuple(p["values"]),
                                                 "also": tuple(p.get("also") or ())})
                                    for p in data["parameters"]))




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
        if name in (*CASE_DIMENSIONS, "case"):
            raise ConfigError(f"{where}.name: {name!r} is a dimension of the case datasets "
                              "(or the sweep's case names); expected another name")
        values = tuple(entry["values"])
        for v in values:
            format_value(v)
        if len({format_value(v) for v in values}) != len(values):
            raise ConfigError(f"{where}.values: expected distinct values (to 6 significant "
                              f"digits), got {list(values)!r}")
        params.append(Parameter(key=key, name=name, values=values, units=entry.get("units", ""),
                                long_name=entry.get("long_name", key),
                                also=tuple(entry.get("also") or ())))
    return tuple(params)





def _checked(settings: dict, motions: set[str], where: str, schema_checked: bool = False
             ) -> None:
    """Build a case of the study and check its motion (:func:`_preflight`); any error is one
    line naming ``where`` and the case."""
    try:
        _preflight(build_case(settings, schema_checked=schema_checked), motions)
    except (ConfigError, WorkspaceError) as exc:
        raise ConfigError(f"{where}: case {settings['name']!r}: {exc}") from None


def _valid_changes(base_settings: dict, changes: dict) -> bool:
    """Whether the valid ``base_settings`` stay valid against the case schema with
    ``changes`` (``{dotted key: value}``) applied, told key by key without validating the
    whole case (:func:`elastokin.model.schema.valid_at`; 1 ms a case, which a sweep of
    10,000 cases paid 10,000 times): every key already there and its new value valid at it.
    False where that cannot be told; the case is then validated whole."""
    schema = case_schema()
    return all(_get(base_settings, key) is not _MISSING and valid_at(value, key, schema)
               for key, value in changes.items())


def _preflight(case, motions: set[str]) -> None:
    """The workspace checks of a case's motion on a coarse grid (:func:`check_motion`), once
    for the cases that share a mechanism and a trajectory (a sweep of masses or materials
    moves them all alike)."""
    key = json.dumps({"mechanism": case.settings["mechanism"],
                      "trajectory": case.settings["trajectory"]}, sort_keys=True)
    if key not in motions:
        check_motion(case)
        motions.add(key)


def build_sweep(name: str, mode: str, params: tuple[Parameter, ...], description: str,
                base_settings: dict, overrides: dict, cases: dict, motions: set[str],
                reading: str = "") -> Sweep:
    """The :class:`Sweep` of ``params`` on the base case changed by ``overrides`` (a
    reading's, ``{dotted key: value}``), with every new case of it built, checked and added to
    ``cases`` (``{case name: dotted overrides of the base settings}``)."""
    sweep = Sweep(name=name, mode=mode, parameters=params, cases=(), description=description,
                  reading=reading)
    names = []
    for point in sweep.points():
        point = {**overrides, **point}
        settings = apply_overrides(base_settings, [_override(k, v) for k, v in point.items()])
        changes = {k: v for k, v in point.items() if _get(base_settings, k) != v}
        case = BASE if settings == base_settings else case_name(changes)
        change_list = tuple(_override(k, v) for k, v in sorted(changes.items()))
        if case in cases and cases[case] != change_list and \
                apply_overrides(base_settings, cases[case]) != settings:
            raise ConfigError(f"sweeps.{name}: case {case!r} stands for two different "
                              f"cases ({', '.join(cases[case])} and {', '.join(change_list)})"
                              "; use values that differ in 6 significant digits")
        if case not in cases:
            settings["name"] = case
            _checked(settings, motions, f"sweeps.{name}",
                     schema_checked=_valid_changes(base_settings, {**point, "name": case}))
            cases[case] = change_list
        names.append(case)
    return Sweep(name=name, mode=mode, parameters=params, cases=tuple(names),
                 description=description, reading=reading)


def sweep_from_spec(name: str, spec: dict, base_settings: dict, overrides: dict, cases: dict,
                    motions: set[str], reading: str = "") -> Sweep:
    """The :class:`Sweep` of a sweep's configuration ``spec`` (``parameters`` or ``product``)
    on the base case changed by ``overrides`` (:func:`build_sweep`).

    Raises
    ------
    ConfigError
        Both ``parameters`` and ``product``, lists of unequal length varied together, two
        parameters of one name, or a case that is not valid.
    """
    if "parameters" in spec and "product" in spec:
        raise ConfigError(f"sweeps.{name}: give either 'parameters' (varied together) "
                          "or 'product' (a grid), not both")
    mode = "product" if "product" in spec else "zip"
    section = "product" if mode == "product" else "parameters"
    params = _parameters(name, spec.get(section), section)
    if mode == "zip" and len({len(p.values) for p in params}) > 1:
        raise ConfigError(f"sweeps.{name}.parameters: parameters varied together need "
                          f"lists of equal length, got "
                          f"{ {p.key: len(p.values) for p in params} }")
    if len({p.name for p in params}) != len(params):
        raise ConfigError(f"sweeps.{name}: parameter names must be distinct")
    return build_sweep(name, mode, params, spec.get("description", ""), base_settings,
                       overrides, cases, motions, reading)
