"""Materials and cross-sections.

A :class:`Material` holds the elastic constants and density of an isotropic material, a
:class:`Section` the geometry of a link's cross-section. The built-in materials (steel, aluminium,
copper) are read from ``data/materials.yaml``, which states the source of every value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from importlib import resources

from ..io import yamltext


@dataclass(frozen=True)
class Material:
    """An isotropic, linear-elastic material.

    Attributes
    ----------
    name : str
    density : float
        Mass density, kg/m^3.
    youngs_modulus : float
        E, Pa.
    shear_modulus : float
        G, Pa.
    poisson_ratio : float
        nu, dimensionless (reported; E and G are used as given).
    source : str
        Where the values come from.
    """

    name: str
    density: float
    youngs_modulus: float
    shear_modulus: float
    poisson_ratio: float
    source: str = ""


@dataclass(frozen=True)
class Section:
    """A solid circular cross-section of radius ``radius`` (m)."""

    radius: float

    @property
    def area(self) -> float:
        """A = pi r^2, m^2."""
        return math.pi * self.radius**2

    @property
    def second_moment(self) -> float:
        """I_y = I_z = pi r^4 / 4, m^4."""
        return math.pi * self.radius**4 / 4.0

    @property
    def polar_moment(self) -> float:
        """I_p = J = pi r^4 / 2, m^4 (the torsion constant of a solid circle)."""
        return math.pi * self.radius**4 / 2.0


@cache
def builtin_materials() -> dict[str, Material]:
    """The built-in materials, by name."""
    text = resources.files("elastokin.model").joinpath("data/materials.yaml").read_text()
    return {name: Material(name=name, **values) for name, values in yamltext.load(text).items()}
