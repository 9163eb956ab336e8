"""Readings of the paper: the same claims tested on other defensible versions of the study.

A reading is a set of case overrides (start from rest, the literal 2 mm links, a faster path)
and replacements of the sweeps' parameters (a materials sweep at fixed platform mass, or along
its diagonal). Its sweeps are the study's sweeps on the reading's base case, each a sweep of its
own (``<reading>--<sweep>``) unless it is the same as the study's; its cases are named from
what they change with respect to the study's base case, so a case that several readings
contain is computed once. With ``time_step_check`` (the default), every sweep of the reading
is also computed at half the time step (``<reading>--<sweep>--half_step``), so that the
acceleration indicators, which carry the links' vibration, can be checked for convergence.

The reading ``as_configured`` is the study's own sweeps; the configuration may give it a
description and its ``time_step_check``, nothing else. A study without ``readings`` has none:
its claims are tested on its sweeps alone, at its one time step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import ConfigError
from ..model.settings import apply_overrides
from .names import BASE, _get, _override

AS_CONFIGURED = "as_configured"
"""The name of the study's own reading."""

HALF_STEP = "half_step"


@dataclass(frozen=True)
class Reading:
    """A reading: its name, description, case overrides, and for each of the study's sweeps
    (by name) the sweep that stands for it in this reading, at the reading's time step and,
    with a time-step check, at half of it; the reading's base case at both."""

    name: str
    description: str
    overrides: dict
    sweeps: dict[str, str]
    half_step_sweeps: dict[str, str] = field(default_factory=dict)
    base_case: str = BASE
    half_step_base_case: str = ""
    time_step: float = 0.0

    def as_dict(self) -> dict:
        from dataclasses import asdict

        return asdict(self)


def build_readings(config: dict | None, sweep_specs: dict, base_settings: dict, build) -> tuple[
                       dict[str, Reading], dict]:
    """The readings of a study's ``readings`` configuration and the sweeps they add.

    Parameters
    ----------
    config
        ``{reading: {description, overrides, sweeps, time_step_check}}``.
    sweep_specs
        The study's ``sweeps`` configuration.
    base_settings
        The study's base case settings.
    build
        ``build(name, spec, overrides, reading) -> Sweep``: a sweep of the study's cases from
        a sweep's configuration ``spec`` on the base case changed by ``overrides``.

    Returns
    -------
    readings, sweeps
        The readings (``as_configured`` first) and the new sweeps by name.
    """
    if not config:
        return {}, {}       # no readings: the claims on the study's sweeps alone
    config = dict(config)
    own = config.pop(AS_CONFIGURED, None) or {}
    extra = sorted(set(own) - {"description", "time_step_check"})
    if extra:
        raise ConfigError(f"readings.{AS_CONFIGURED}.{extra[0]}: the study's own reading takes "
                          "only a description and time_step_check")
    entries = {AS_CONFIGURED: {"description": own.get(
        "description", "the study's sweeps as configured"), **own}, **config}
    readings, new = {}, {}
    for name, entry in entries.items():
        overrides = dict(entry.get("overrides") or {})
        replaced = entry.get("sweeps") or {}
        unknown = sorted(set(replaced) - set(sweep_specs))
        if unknown:
            raise ConfigError(f"readings.{name}.sweeps.{unknown[0]}: not a sweep of the study; "
                              f"expected one of: {', '.join(sweep_specs)}")
        settings = apply_overrides(base_settings, [_override(k, v) for k, v in overrides.items()])
        dt = float(_get(settings, "integration.time_step"))
        variants = [("", overrides)]
        if entry.get("time_step_check", True):
            variants.append((HALF_STEP, {**overrides, "integration.time_step": dt / 2}))
        maps: dict[str, dict[str, str]] = {}
        bases: dict[str, str] = {}
        for variant, changes in variants:
            maps[variant] = {}
            for sweep_name, spec in sweep_specs.items():
                spec = {**(spec or {}), **(replaced.get(sweep_name) or {})}
                if sweep_name in replaced:
                    spec.pop("parameters" if "product" in replaced[sweep_name] else "product",
                              None)
                if not changes and sweep_name not in replaced:
                    maps[variant][sweep_name] = sweep_name      # the study's own sweep
                    continue
                full = "--".join(filter(None, (name, sweep_name, variant)))
                sweep = build(full, spec, changes, name)
                new[full] = sweep
                maps[variant][sweep_name] = full
            bases[variant] = build("--".join(filter(None, (name, "base", variant))), {},
                                   changes, name).cases[0]
        readings[name] = Reading(
            name=name, description=str(entry.get("description", "")), overrides=overrides,
            sweeps=maps[""], half_step_sweeps=maps.get(HALF_STEP, {}), base_case=bases[""],
            half_step_base_case=bases.get(HALF_STEP, ""), time_step=dt)
    return readings, new


def reading_table(table, reading: Reading, half_step: bool = False):
    """The indicator table of one reading, relabelled as if it were the study: its sweeps
    under the study's sweep names and its base case as ``base``."""
    sweeps = reading.half_step_sweeps if half_step else reading.sweeps
    base = reading.half_step_base_case if half_step else reading.base_case
    inverse = {actual: name for name, actual in sweeps.items()}
    t = table[table["sweep"].isin(list(inverse))].copy()
    t["sweep"] = t["sweep"].map(inverse)
    if base != BASE:
        t.loc[t["case"] == BASE, "case"] = "study-base"
        t.loc[t["case"] == base, "case"] = BASE
    return t


def reading_sweep_parameters(reading: Reading, sweep_parameters: dict,
                             half_step: bool = False) -> dict:
    """``{study sweep name: {dimension: dotted key}}`` of the reading's sweeps."""
    sweeps = reading.half_step_sweeps if half_step else reading.sweeps
    return {name: sweep_parameters[actual] for name, actual in sweeps.items()}
