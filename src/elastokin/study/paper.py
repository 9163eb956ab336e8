"""The source paper's eleven claims, as data: each statement, its figure, the checks that test
it on the indicator table and the function that derives its reason when it is not reproduced.

The claims are those of Chen, Liang, Deng and Wang (Journal of Vibroengineering, article 1822),
Figs. 3–13; ``docs/model.md`` says how each is read.
"""

from __future__ import annotations

from . import reasons
from .checks import Check, Claim

_MASS, _RADIUS = ("platform.mass",), ("section.radius",)
_MATERIALS = reasons.MATERIALS

PAPER_CLAIMS: tuple[Claim, ...] = (
    Claim(1, 3, "Platform mass ↑: |displacement error| ↑, mean velocity and acceleration "
                "error ↓", (
        Check("|displacement error| rises with the platform mass", "trend", _MASS,
              "displacement_error", "mean", "rising"),
        Check("mean velocity error falls with the platform mass", "trend", _MASS,
              "velocity_error", "mean", "falling"),
        Check("mean acceleration error falls with the platform mass", "trend", _MASS,
              "acceleration_error", "mean", "falling"),
    ), reasons.reason_mass_errors),
    Claim(2, 4, "Link radius ↑: |displacement error| and velocity error ↓, mean acceleration "
                "error ↑", (
        Check("|displacement error| falls with the link radius", "trend", _RADIUS,
              "displacement_error", "mean", "falling"),
        Check("mean velocity error falls with the link radius", "trend", _RADIUS,
              "velocity_error", "mean", "falling"),
        Check("mean acceleration error rises with the link radius", "trend", _RADIUS,
              "acceleration_error", "mean", "rising"),
    ), reasons.reason_radius_errors),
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
    ), reasons.reason_materials_errors),
    Claim(4, 6, "The maximum equivalent stress is on limb 1, about 6 MPa on the reference "
                "trajectory", (
        Check("largest maximum equivalent stress on limb 1", "largest_limb", (),
              "equivalent_stress", "max", "1"),
        Check("maximum equivalent stress of limb 1 about 6 MPa", "value", (),
              "equivalent_stress", "max", None, limb="1"),
    ), reasons.reason_measured),
    Claim(5, 7, "Platform mass ↓: mean equivalent stress ↓", (
        Check("mean equivalent stress of each limb rises with the platform mass", "trend", _MASS,
              "equivalent_stress", "mean", "rising", limb="each"),
    ), reasons.reason_measured),
    Claim(6, 8, "Link cross-section ↑: mean equivalent stress of each limb ↓; limb 1 carries "
                "the largest", (
        Check("mean equivalent stress of each limb falls with the link radius", "trend", _RADIUS,
              "equivalent_stress", "mean", "falling", limb="each"),
        Check("limb 1 has the largest mean equivalent stress at every radius", "largest_limb",
              _RADIUS, "equivalent_stress", "mean", "1"),
    ), reasons.reason_measured),
    Claim(7, 9, "Materials have little influence on the equivalent stress", (
        Check("mean equivalent stress of each limb varies little over the material "
              "combinations, against its variation over the link radii", "spread", _MATERIALS,
              "equivalent_stress", "mean", _RADIUS),
    ), reasons.reason_materials_stress),
    Claim(8, 10, "The natural frequency varies with the pose along the trajectory", (
        Check("first natural frequency changes along the path", "varies", (),
              "first_natural_frequency", "mean", None),
    ), reasons.reason_measured),
    Claim(9, 11, "Platform mass ↑: first natural frequency ↓", (
        Check("mean first natural frequency falls with the platform mass", "trend", _MASS,
              "first_natural_frequency", "mean", "falling"),
    ), reasons.reason_measured),
    Claim(10, 12, "Materials: highest natural frequency with steel platform and links, lowest "
                  "with copper links", (
        Check("highest mean first natural frequency: steel platform and links", "argmax",
              _MATERIALS, "first_natural_frequency", "mean",
              {"materials.platform": "steel", "materials.links": "steel"}),
        Check("lowest mean first natural frequency: copper links", "argmin", _MATERIALS,
              "first_natural_frequency", "mean", {"materials.links": "copper"}),
    ), reasons.reason_materials_frequency),
    Claim(11, 13, "Link radius ↑: first natural frequency ↑", (
        Check("mean first natural frequency rises with the link radius", "trend", _RADIUS,
              "first_natural_frequency", "mean", "rising"),
    ), reasons.reason_measured),
)
"""The source paper's eleven claims as checks on the indicator table."""
