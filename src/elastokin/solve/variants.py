"""The model-variant table: what each model option beyond the paper changes on a case.

:func:`model_variants` runs a case as configured (the default model) and with each option of
:data:`MODEL_OPTIONS` switched on alone, and reduces each run to the three headline results:
the lowest first natural frequency along the path, the peak platform displacement error
(magnitude of the translation Δp) and the peak von Mises stress of all links, each with its
change against the default, and the wall-clock time of the run.
"""

from __future__ import annotations

import copy
import time

import numpy as np
import pandas as pd

from ..model.config import build_case
from .case import simulate

#: The model options of the table: case key under ``model`` → value that switches it on.
MODEL_OPTIONS: dict[str, object] = {"geometric_stiffness": True}


def _headline(result) -> dict[str, float]:
    return {
        "f1_min_hz": float(result.natural_frequency[:, 0].min()),
        "peak_displacement_m": float(np.linalg.norm(result.displacement_error[:, :3],
                                                    axis=-1).max()),
        "peak_stress_pa": float(result.equivalent_stress.max()),
    }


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
        One row per variant (``variant`` = "default" or the option's name): ``f1_min_hz`` (Hz),
        ``peak_displacement_m`` (m), ``peak_stress_pa`` (Pa), their relative changes against
        the default (``*_change``, dimensionless) and ``seconds`` (wall-clock time of the run,
        the solver's compiled code already loaded).
    """
    options = MODEL_OPTIONS if options is None else options
    base = copy.deepcopy(settings)
    base.pop("model", None)
    simulate(build_case(base))              # loads the compiled kernels: not in the timings
    rows = []
    for name, value in [("default", None), *options.items()]:
        variant = copy.deepcopy(base)
        if value is not None:
            variant["model"] = {name: value}
        start = time.perf_counter()
        result = simulate(build_case(variant))
        rows.append({"variant": name, **_headline(result),
                     "seconds": time.perf_counter() - start})
    table = pd.DataFrame(rows)
    for column in ("f1_min_hz", "peak_displacement_m", "peak_stress_pa"):
        table[column.rsplit("_", 1)[0] + "_change"] = table[column] / table[column].iloc[0] - 1
    return table
