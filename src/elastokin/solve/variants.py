"""The model-variant table: what each model option beyond the paper changes on a case.

:func:`model_variants` runs a case as configured (the default model) and with each option of
:data:`MODEL_OPTIONS` switched on alone, and reduces each run to the three headline results:
the lowest first natural frequency along the path, the peak platform displacement error
(magnitude of the translation Δp) and the peak von Mises stress of all links, each with its
change against the default, and the wall-clock time of the run. An option that needs another
element (shear deformation: ``hermite3``) is measured against the default model with that
element, a row of its own.
"""

from __future__ import annotations

import copy
import time

import numpy as np
import pandas as pd

from ..model.config import build_case
from .case import simulate

#: Joint springs of an ordinary rod guide and ball joint (assumed; docs/model.md §4.7), N/m,
#: N·m/rad, N/m: against a reference link's EA/L ≈ 9e8 N/m and 3EI/L ≈ 2.6e5 N·m/rad.
ORDINARY_JOINTS: dict[str, float] = {"clamp_translation": 2e8, "clamp_rotation": 3e5,
                                     "spherical_translation": 1e8}

#: The model options of the table: case key under ``model`` → value that switches it on.
MODEL_OPTIONS: dict[str, object] = {"geometric_stiffness": True, "shear_deformation": True,
                                    "joint_stiffness": ORDINARY_JOINTS}

#: Options that need other case keys (an element that has the option): those overrides, and
#: the name of the row of the default model with them, against which the option is measured.
REQUIRES: dict[str, tuple[str, dict]] = {
    "shear_deformation": ("default_hermite3", {"discretization": {"element": "hermite3"}}),
}


def _headline(result) -> dict[str, float]:
    return {
        "f1_min_hz": float(result.natural_frequency[:, 0].min()),
        "peak_displacement_m": float(np.linalg.norm(result.displacement_error[:, :3],
                                                    axis=-1).max()),
        "peak_stress_pa": float(result.equivalent_stress.max()),
    }


def _setting(variant: dict) -> str:
    """The case keys that make a variant, as one line: ``model.joint_stiffness = {...}``."""
    def text(v) -> str:
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k}: {text(x)}" for k, x in v.items()) + "}"
        if isinstance(v, bool):
            return str(v).lower()
        return f"{v:g}" if isinstance(v, float) else str(v)

    keys = {f"model.{k}": v for k, v in (variant.get("model") or {}).items()}
    element = variant.get("discretization", {}).get("element")
    if element != "hermite5":
        keys["discretization.element"] = element
    return "; ".join(f"{k} = {text(v)}" for k, v in keys.items())


def model_variants(settings: dict, options: dict[str, object] | None = None) -> pd.DataFrame:
    """Run the case of ``settings`` with the default model and with each option on.

    Parameters
    ----------
    settings : dict
        A case configuration (plain data, as read from YAML); its own ``model`` key, if any, is
        replaced by the defaults for the first row.
    options : dict, optional
        Option name → value, each run alone; by default :data:`MODEL_OPTIONS`.

    Returns
    -------
    pandas.DataFrame
        One row per variant (``variant`` = "default", the option's name, or the default model
        with the keys an option needs, :data:`REQUIRES`): ``reference`` the row its changes
        are measured against, ``setting`` the case keys that make the variant (one line),
        ``f1_min_hz`` (Hz), ``peak_displacement_m`` (m),
        ``peak_stress_pa`` (Pa), their relative changes against the reference (``*_change``,
        dimensionless) and ``seconds`` (wall-clock time of the run, the solver's compiled code
        already loaded).
    """
    options = MODEL_OPTIONS if options is None else options
    base = copy.deepcopy(settings)
    base.pop("model", None)
    simulate(build_case(base))              # loads the compiled kernels: not in the timings
    runs = [("default", None, {}, "default")]
    for name, value in options.items():
        reference, overrides = REQUIRES.get(name, ("default", {}))
        if reference not in [r[0] for r in runs]:
            runs.append((reference, None, overrides, "default"))
        runs.append((name, value, overrides, reference))
    rows = []
    for name, value, overrides, reference in runs:
        variant = copy.deepcopy(base)
        for section, keys in overrides.items():
            variant[section] = {**variant.get(section, {}), **keys}
        if value is not None:
            variant["model"] = {name: value}
        start = time.perf_counter()
        result = simulate(build_case(variant))
        rows.append({"variant": name, "reference": reference,
                     "setting": _setting(variant), **_headline(result),
                     "seconds": time.perf_counter() - start})
    table = pd.DataFrame(rows)
    first = table.set_index("variant")
    for column in ("f1_min_hz", "peak_displacement_m", "peak_stress_pa"):
        of_reference = first.loc[table["reference"], column].to_numpy()
        table[column.rsplit("_", 1)[0] + "_change"] = table[column] / of_reference - 1
    return table
