"""Global sensitivity: Sobol indices of the study's outputs over ranges of case parameters.

The inputs are independent and uniform on the configured ranges; the sample is Saltelli's
scheme on a scrambled Sobol sequence (SALib, first-order and total indices, no second order:
N (D + 2) cases for D parameters and N base samples). The indices are estimated with
Saltelli's and Jansen's estimators and bootstrap confidence intervals (SALib's
``analyze.sobol``), at every base sample size N' = N/2^k down to :data:`SMALLEST_BASE`, so that
a reader sees whether they have converged: SALib lays the sample out base sample by base
sample (blocks of D + 2 rows), so its first N' blocks are the sample of size N'.

The model enters only through an evaluation function, ``evaluate(list of {dotted key: value})
-> outputs (n, n_outputs)``: the workflow runs cases of the solver and reduces each to its
indicators (:func:`outputs_of`); the tests swap in the Ishigami function, whose indices are known
in closed form.

Categorical parameters (a material) are not offered: Saltelli's estimators need inputs with a
probability measure on an interval; a material is three points with no order, and an index
over an arbitrary numbering of them would depend on the numbering. Sweep the materials (the
``materials`` product sweep) and compare the Sobol indices of E and ρ instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import ConfigError
from ..io.atomic import atomic_write
from ..io.netcdf import global_attributes
from ..provenance import data_digest, installed_version

SMALLEST_BASE = 8
"""The smallest base sample size at which the indices are reported."""

OUTPUTS = {
    "peak_displacement_error": ("displacement_error", "max", "m",
                                "peak translational displacement error of the platform"),
    "peak_stress": ("equivalent_stress", "max", "Pa",
                    "peak equivalent stress of the most loaded limb"),
    "lowest_first_frequency": ("first_natural_frequency", "min", "Hz",
                               "lowest first natural frequency along the path"),
    "mean_first_frequency": ("first_natural_frequency", "mean", "Hz",
                             "mean first natural frequency along the path"),
}
"""The outputs a sensitivity study can ask for: (quantity, statistic of the indicator table,
units, long name); ``peak_stress`` is the largest over the limbs."""


@dataclass(frozen=True)
class SobolParameter:
    """One uncertain input: a dotted case key, uniform on [low, high]."""

    key: str
    name: str
    low: float
    high: float
    units: str = ""
    long_name: str = ""
    also: tuple[str, ...] = ()
    """More dotted keys that take the same value (both ratios of Rayleigh damping, say)."""


@dataclass(frozen=True)
class SobolSpec:
    """A sensitivity study: parameters, base sample size N (a power of 2), outputs, the seed of
    the scrambled Sobol sequence and the number of bootstrap resamples."""

    parameters: tuple[SobolParameter, ...]
    base_samples: int
    outputs: tuple[str, ...]
    seed: int = 1
    resamples: int = 200
    confidence: float = 0.95

    @property
    def problem(self) -> dict:
        """The problem as SALib describes it."""
        return {"num_vars": len(self.parameters),
                "names": [p.name for p in self.parameters],
                "bounds": [[p.low, p.high] for p in self.parameters]}

    @property
    def n_cases(self) -> int:
        return self.base_samples * (len(self.parameters) + 2)

    @property
    def sample_sizes(self) -> list[int]:
        """N, N/2, … down to :data:`SMALLEST_BASE` (increasing)."""
        sizes, n = [], self.base_samples
        while n >= SMALLEST_BASE:
            sizes.append(n)
            n //= 2
        return sorted(sizes)


def sobol_spec(config: dict, where: str = "sensitivity") -> SobolSpec:
    """The :class:`SobolSpec` of a study's ``sensitivity`` configuration (plain data).

    Raises
    ------
    ConfigError
        A range that is not low < high, a base sample size that is not a power of 2 of at
        least :data:`SMALLEST_BASE`, an unknown output, fewer than two parameters.
    """
    params = []
    for key, entry in (config.get("parameters") or {}).items():
        low, high = (entry.get("range") or [None, None]) if isinstance(entry, dict) else entry
        if not (isinstance(low, (int, float)) and isinstance(high, (int, float)) and low < high):
            raise ConfigError(f"{where}.parameters.{key}.range: expected [low, high] with "
                              f"low < high, got {[low, high]!r}")
        entry = entry if isinstance(entry, dict) else {}
        params.append(SobolParameter(key=key, name=entry.get("name", key.replace(".", "_")),
                                     low=float(low), high=float(high),
                                     units=entry.get("units", ""),
                                     long_name=entry.get("long_name", key),
                                     also=tuple(entry.get("also") or ())))
    if len(params) < 2:
        raise ConfigError(f"{where}.parameters: expected at least two parameters, got "
                          f"{len(params)}")
    n = config.get("base_samples", 64)
    if isinstance(n, bool) or not isinstance(n, int) or n < SMALLEST_BASE or n & (n - 1):
        raise ConfigError(f"{where}.base_samples: expected a power of 2 >= {SMALLEST_BASE}, "
                          f"got {n!r}")
    outputs = tuple(config.get("outputs") or OUTPUTS)
    unknown = [o for o in outputs if o not in OUTPUTS]
    if unknown:
        raise ConfigError(f"{where}.outputs: unknown output {unknown[0]!r}; expected one of: "
                          f"{', '.join(OUTPUTS)}")
    return SobolSpec(parameters=tuple(params), base_samples=n, outputs=outputs,
                     seed=int(config.get("seed", 1)),
                     resamples=int(config.get("resamples", 200)))


def sample(spec: SobolSpec, cache: str | Path | None = None) -> np.ndarray:
    """Saltelli's sample (n_cases, D) of the parameters, in SALib's block layout.

    With a ``cache`` folder, the sample is kept there (``sobol-<digest>.npy``) under a digest
    of everything that makes it: the problem, the base sample size, the seed, the options and
    SALib's version. The workflow draws the sample each time it reads the Snakefile, and
    importing SALib's sampler (it imports ``scipy.stats``) costs about 1 s of that; a cache
    that cannot be read or written is the same as none."""
    if cache is not None:
        path = Path(cache) / f"sobol-{_sample_digest(spec)}.npy"
        try:
            X = np.load(path, allow_pickle=False)
            if X.shape == (spec.n_cases, len(spec.parameters)) and X.dtype == float:
                return X
        except (OSError, ValueError):
            pass
    from SALib.sample import sobol

    X = sobol.sample(spec.problem, spec.base_samples, calc_second_order=False,
                     scramble=True, seed=spec.seed)
    if cache is not None:
        try:
            atomic_write(path, lambda tmp: np.save(tmp, X, allow_pickle=False))
        except OSError:
            pass
    return X


def _sample_digest(spec: SobolSpec) -> str:
    return data_digest({"problem": spec.problem, "base_samples": spec.base_samples,
                        "seed": spec.seed, "calc_second_order": False, "scramble": True,
                        "SALib": installed_version("SALib")})[:32]


def points(spec: SobolSpec, X: np.ndarray) -> list[dict[str, float]]:
    """The cases of a sample: ``{dotted key: value}`` each, values rounded to 6 significant
    digits (the precision of case names)."""
    return [{key: float(f"{x:.6g}") for p, x in zip(spec.parameters, row)
             for key in (p.key, *p.also)} for row in X]


def outputs_of(table, cases: list[str], outputs) -> np.ndarray:
    """The outputs (n_cases, n_outputs) of cases, from their indicator table."""
    Y = np.empty((len(cases), len(outputs)))
    index = {c: i for i, c in enumerate(cases)}
    for j, name in enumerate(outputs):
        quantity, statistic = OUTPUTS[name][:2]
        rows = table[(table["quantity"] == quantity) & (table["statistic"] == statistic)]
        best = rows.groupby("case")["value"].max()   # the most loaded limb for the stress
        for case, value in best.items():
            if case in index:
                Y[index[case], j] = value
    return Y


def analyze(spec: SobolSpec, X: np.ndarray, Y: np.ndarray, output_units=None,
            output_long_names=None) -> xr.Dataset:
    """First-order and total Sobol indices with bootstrap confidence intervals, for each
    output, parameter and base sample size; the sample and the outputs alongside.

    Returns
    -------
    xarray.Dataset
        ``first_order``, ``total`` and their ``*_confidence`` (half-widths of the
        ``spec.confidence`` intervals) over (output, parameter, base_samples); ``sample``
        (case, parameter) and ``output_value`` (case, output).
    """
    from SALib.analyze import sobol

    names = list(spec.outputs)
    D = len(spec.parameters)
    sizes = spec.sample_sizes
    shape = (len(names), D, len(sizes))
    S1, ST, S1c, STc = (np.full(shape, np.nan) for _ in range(4))
    for j in range(len(names)):
        for k, n in enumerate(sizes):
            y = Y[: n * (D + 2), j]
            if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
                continue           # a constant output has no indices
            res = sobol.analyze(spec.problem, y, calc_second_order=False,
                                num_resamples=spec.resamples, conf_level=spec.confidence,
                                seed=spec.seed)
            S1[j, :, k], ST[j, :, k] = res["S1"], res["ST"]
            S1c[j, :, k], STc[j, :, k] = res["S1_conf"], res["ST_conf"]
    units = output_units or [OUTPUTS[o][2] if o in OUTPUTS else "" for o in names]
    long_names = output_long_names or [OUTPUTS[o][3] if o in OUTPUTS else o for o in names]
    dims = ("output", "parameter", "base_samples")
    level = f"{spec.confidence:.0%}"
    return xr.Dataset(
        {"first_order": (dims, S1, {"units": "1", "long_name": "first-order Sobol index"}),
         "total": (dims, ST, {"units": "1", "long_name": "total Sobol index"}),
         "first_order_confidence": (dims, S1c, {
             "units": "1", "long_name": f"half-width of the {level} bootstrap confidence "
                                        "interval of the first-order index"}),
         "total_confidence": (dims, STc, {
             "units": "1", "long_name": f"half-width of the {level} bootstrap confidence "
                                        "interval of the total index"}),
         # columns of different units: no udunits string, the units are the label coordinates
         "sample": (("case", "parameter"), X, {
             "long_name": "sampled parameter value",
             "comment": "each column in the units of its parameter_units"}),
         "output_value": (("case", "output"), Y, {
             "long_name": "output of the case",
             "comment": "each column in the units of its output_units"})},
        coords={"output": ("output", names, {"long_name": "output"}),
                "output_units": ("output", units, {"long_name": "units of the output"}),
                "output_long_name": ("output", long_names, {"long_name": "output"}),
                "parameter": ("parameter", [p.name for p in spec.parameters],
                              {"long_name": "uncertain parameter"}),
                "parameter_key": ("parameter", [p.key for p in spec.parameters],
                                  {"long_name": "dotted case key"}),
                "parameter_units": ("parameter", [p.units for p in spec.parameters],
                                    {"long_name": "units of the parameter"}),
                "parameter_long_name": ("parameter", [p.long_name for p in spec.parameters],
                                        {"long_name": "what the parameter is"}),
                "low": ("parameter", [p.low for p in spec.parameters],
                        {"long_name": "lower bound", "comment": "in parameter_units"}),
                "high": ("parameter", [p.high for p in spec.parameters],
                         {"long_name": "upper bound", "comment": "in parameter_units"}),
                "base_samples": ("base_samples", sizes,
                                 {"units": "1", "long_name": "base sample size N"}),
                "case": ("case", np.arange(len(X)), {"long_name": "case of the sample"})},
        attrs={**global_attributes("elastokin Sobol sensitivity indices",
                                   f"Sobol indices of {len(names)} outputs over {len(X)} cases"),
               "method": (
                   "Saltelli sampling on a scrambled Sobol sequence (SALib), first-order "
                   "(Saltelli 2010) and total (Jansen 1999) estimators, bootstrap confidence "
                   "intervals"),
               "seed": spec.seed, "resamples": spec.resamples, "n_cases": len(X)})


def spec_as_dict(spec: SobolSpec) -> dict:
    """Plain data (what a workflow rule passes to its script); :func:`spec_from_dict` reverses."""
    from dataclasses import asdict

    return asdict(spec)


def spec_from_dict(data: dict) -> SobolSpec:
    params = tuple(SobolParameter(**{**p, "also": tuple(p.get("also") or ())})
                   for p in data["parameters"])
    return SobolSpec(**{**data, "parameters": params, "outputs": tuple(data["outputs"])})


def run_sensitivity(spec: SobolSpec, evaluate: Callable[[list[dict]], np.ndarray]) -> xr.Dataset:
    """Sample, evaluate and analyse: the whole sensitivity study with ``evaluate`` as the model
    (the solver's cases in the workflow, a closed-form function in the tests)."""
    X = sample(spec)
    Y = np.asarray(evaluate(points(spec, X)), dtype=float)
    if Y.shape != (len(X), len(spec.outputs)):
        raise ValueError(f"evaluate: expected outputs of shape {(len(X), len(spec.outputs))}, "
                         f"got {Y.shape}")
    return analyze(spec, X, Y)


def ranking(ds: xr.Dataset) -> list[dict]:
    """For each output, the parameters by decreasing total index at the largest sample size,
    with both indices and their confidence half-widths (the report's ranking table)."""
    last = ds.isel(base_samples=-1)
    out = []
    for output in ds["output"].values:
        sel = last.sel(output=output)
        order = np.argsort(-np.nan_to_num(sel["total"].values, nan=-1))
        out.append({"output": str(output), "parameters": [
            {"parameter": str(ds["parameter"].values[i]),
             "total": float(sel["total"].values[i]),
             "total_confidence": float(sel["total_confidence"].values[i]),
             "first_order": float(sel["first_order"].values[i]),
             "first_order_confidence": float(sel["first_order_confidence"].values[i])}
            for i in order]})
    return out
