"""Quantities for humans, written once for the datasets, the tables, the figures and the report:
names, labels, units (udunits spelling, ``m/s^2``) and SI prefixes.

>>> si_scale(2.5e-5, "m"), format_quantity(5.8e6, "Pa")
((1000000.0, 'µm'), '5.8 MPa')
"""

from __future__ import annotations

import math

COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")
"""The platform's six DOF h_0: translation of B (x, y, z), small rotation (rx, ry, rz)."""

AXES = ("x", "y", "z")
"""The fixed-frame axes: the components of a translation and of a small rotation in datasets."""

CASE_DIMENSIONS = ("time", "modal_time", "centre_line_time", "limb", "revolute_limb", "station",
                   "mode", "axis")
"""The dimensions of a case dataset: a sweep's parameter may not take one of their names."""

COMPONENT_UNITS = {
    "displacement": ("m", "rad"), "velocity": ("m/s", "rad/s"), "acceleration": ("m/s^2", "rad/s^2")
}
"""Units of the translational and the rotational components of each platform error."""

ERROR_QUANTITIES = ("displacement_error", "velocity_error", "acceleration_error")
"""Platform error quantities (their translational part, along the axes x, y, z); their
indicators use the translational magnitude."""

ROTATION = {"displacement_error": "rotation_error", "velocity_error": "angular_velocity_error",
            "acceleration_error": "angular_acceleration_error"}
"""The rotational part of each platform error quantity: the dataset variable (rad, rad/s, rad/s^2
about the axes x, y, z)."""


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


TRANSLATION_UNITS = {f"{q}_error": lin for q, (lin, _) in COMPONENT_UNITS.items()}
"""Units of the translational part (and the magnitude) of each error quantity."""
ROTATION_UNITS = {f"{q}_error": ang for q, (_, ang) in COMPONENT_UNITS.items()}
"""Units of the rotational part of each error quantity."""
QUANTITY_LABEL = {q: q.replace("_", " ") for q in ERROR_QUANTITIES}
"""Axis and legend labels of the error quantities."""
SHORT_LABEL = {"displacement_error": "displ.", "velocity_error": "vel.",
               "acceleration_error": "accel."}
"""Table headers of the error quantities."""
STATISTIC_LABEL = {"mean": "mean", "rms": "RMS", "max": "max", "min": "min"}
"""How a statistic over the trajectory is written."""


def pretty_units(units: str) -> str:
    """Units for display: ``m/s^2`` → ``m/s²``."""
    return units.replace("^2", "²").replace("^3", "³")


def label(quantity: str, statistic: str, limb: str = "") -> str:
    """``label("equivalent_stress", "max", "1") == 'max equivalent stress of limb 1'``."""
    return (f"{STATISTIC_LABEL[statistic]} {quantity.replace('_', ' ')}"
            + (f" of limb {limb}" if limb else ""))
