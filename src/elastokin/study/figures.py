"""The study's figures as specifications: kind, source sweep, parameter axis, title and caption.

A figure is plain data (:class:`Figure`) built from the study configuration by
:func:`figure_spec`; :mod:`elastokin.present.figures` draws it from the sweep dataset and its
indicator table. This module knows nothing of the mechanism, so the figures' source digest does
not change with the model.
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field
from typing import Literal

from ..errors import ConfigError

NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")
"""What a name that becomes part of a file name may contain."""

FigureKind = Literal["errors_time", "stress_time", "frequencies_time", "errors", "stress",
                     "frequency"]
TIME_KINDS = ("errors_time", "stress_time", "frequencies_time")
TREND_KINDS = ("errors", "stress", "frequency")
FIGURE_KINDS = TIME_KINDS + TREND_KINDS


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
        return asdict(self)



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


def figure_spec(sweep, spec: dict, where: str) -> Figure:
    """The :class:`Figure` of the configuration entry ``spec`` (at ``where``) of ``sweep``.

    Raises
    ------
    ConfigError
        An unknown kind, a trend figure of a sweep without parameters or of more than two
        dimensions, an axis that is not a dimension of the sweep, or a bad file stem.
    """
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
    if not NAME.match(name):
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
