"""Design optimisation: the link design that minimises link mass and/or the platform's peak
displacement error along the trajectory, under a stress and a frequency constraint.

Design variables are case keys: real ones on an interval (the link radius) and categorical
ones among named values (the links' material). Every design is a whole case along the study's
trajectory; its outputs are the indicators of :data:`~elastokin.study.sensitivity.OUTPUTS`
and the link mass, n_limbs ρ A L of the links (kg). Constraints, both along the trajectory:

* peak equivalent stress of the most loaded limb ≤ allowable stress of the link material /
  safety factor;
* lowest first natural frequency ≥ a limit, Hz.

They enter pymoo as normalised inequalities g ≤ 0 (``σ_max / σ_allowed − 1`` and
``1 − f_min / f_limit``), so that both weigh alike in the constrained dominance.

The search is pymoo's genetic algorithm for mixed variables (``MixedVariableGA``); with two
objectives its survival is NSGA-II's (non-dominated rank and crowding distance). The result is
every evaluated design, not only the last population: the Pareto front is the non-dominated
set of all feasible designs. The design *chosen* from a two-objective front is its knee, the
design nearest to the ideal point once each objective is scaled to [0, 1] over the front; with
one objective it is the best feasible design.

The model enters only through ``evaluate(list of {dotted key: value}) -> outputs (n, 4)`` in
the order of :data:`EVALUATED`: the workflow runs cases of the solver, the tests a closed form.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np
import xarray as xr

from ..errors import ConfigError
from ..model.config import build_case
from ..model.materials import builtin_materials
from ..model.settings import apply_overrides
from .names import _override
from .sensitivity import OUTPUTS

EVALUATED = ("peak_displacement_error", "peak_stress", "lowest_first_frequency")
"""The solver's outputs a design is evaluated for (names of ``sensitivity.OUTPUTS``)."""

OBJECTIVES = {
    "link_mass": ("kg", "mass of the flexible links"),
    "peak_displacement_error": OUTPUTS["peak_displacement_error"][2:],
}
"""The objectives an optimisation can minimise: (units, long name)."""

MATERIAL_KEY = "materials.links"


@dataclass(frozen=True)
class DesignVariable:
    """A design variable: a dotted case key, real on [low, high] or one of ``choices``."""

    key: str
    name: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    units: str = ""
    long_name: str = ""

    @property
    def categorical(self) -> bool:
        return bool(self.choices)


@dataclass(frozen=True)
class OptimisationSpec:
    """An optimisation: variables, objectives (one or two of :data:`OBJECTIVES`), the
    constraints (allowable stress per link material, Pa; the safety factor; the lowest first
    natural frequency allowed, Hz), the genetic algorithm's population and generations, the
    seed, and case overrides common to every design."""

    variables: tuple[DesignVariable, ...]
    objectives: tuple[str, ...]
    allowable_stress: dict
    safety_factor: float
    min_first_frequency: float
    population: int = 16
    generations: int = 8
    seed: int = 1
    overrides: dict | None = None

    @property
    def n_evaluations(self) -> int:
        """At most population x generations designs (duplicates are not evaluated twice)."""
        return self.population * self.generations


def optimisation_spec(config: dict, base_settings: dict,
                      where: str = "optimisation") -> OptimisationSpec:
    """The :class:`OptimisationSpec` of a study's ``optimisation`` configuration.

    Raises
    ------
    ConfigError
        A range that is not low < high, an unknown material among the choices, a link
        material without an allowable stress, an unknown objective.
    """
    variables = []
    for key, entry in (config.get("variables") or {}).items():
        name = entry.get("name", key.replace(".", "_"))
        common = {"key": key, "name": name, "units": entry.get("units", ""),
                  "long_name": entry.get("long_name", key)}
        if "choices" in entry:
            variables.append(DesignVariable(choices=tuple(entry["choices"]), **common))
            continue
        low, high = entry.get("range") or (None, None)
        if not (isinstance(low, (int, float)) and isinstance(high, (int, float)) and low < high):
            raise ConfigError(f"{where}.variables.{key}.range: expected [low, high] with "
                              f"low < high, got {[low, high]!r}")
        variables.append(DesignVariable(low=float(low), high=float(high), **common))
    if not variables:
        raise ConfigError(f"{where}.variables: expected at least one design variable, got none")
    objectives = tuple(config.get("objectives") or ("link_mass", "peak_displacement_error"))
    unknown = [o for o in objectives if o not in OBJECTIVES]
    if unknown or not 1 <= len(objectives) <= 2:
        raise ConfigError(f"{where}.objectives: expected one or two of {', '.join(OBJECTIVES)}, "
                          f"got {list(objectives)!r}")
    constraints = config.get("constraints") or {}
    allowable = {str(k): float(v) for k, v in (constraints.get("allowable_stress") or {}).items()}
    overrides = dict(config.get("overrides") or {})
    known = set(builtin_materials()) | set((base_settings.get("materials") or {}).get("custom")
                                            or {})
    materials = {v.key: v.choices for v in variables if v.categorical}
    base_material = overrides.get(MATERIAL_KEY, base_settings["materials"]["links"])
    for material in materials.get(MATERIAL_KEY, (base_material,)):
        if material not in known:
            raise ConfigError(f"{where}.variables.{MATERIAL_KEY}.choices: unknown material "
                              f"{material!r}; expected one of: {', '.join(sorted(known))}")
        if material not in allowable:
            raise ConfigError(f"{where}.constraints.allowable_stress: expected a value for the "
                              f"link material {material!r}, got {sorted(allowable)}")
    return OptimisationSpec(
        variables=tuple(variables), objectives=objectives, allowable_stress=allowable,
        safety_factor=float(constraints.get("safety_factor", 1.0)),
        min_first_frequency=float(constraints.get("min_first_frequency", 0.0)),
        population=int(config.get("population", 16)),
        generations=int(config.get("generations", 8)), seed=int(config.get("seed", 1)),
        overrides=overrides)


def spec_as_dict(spec: OptimisationSpec) -> dict:
    """Plain data (what a workflow rule passes to its script); :func:`spec_from_dict` reverses."""
    return asdict(spec)


def spec_from_dict(data: dict) -> OptimisationSpec:
    variables = tuple(DesignVariable(**{**v, "choices": tuple(v.get("choices") or ())})
                      for v in data["variables"])
    return OptimisationSpec(**{**data, "variables": variables,
                               "objectives": tuple(data["objectives"])})


def design_settings(spec: OptimisationSpec, base_settings: dict, design: dict,
                    name: str = "design") -> dict:
    """The case settings of a design ``{dotted key: value}``: the base case, the
    optimisation's overrides, then the design."""
    changes = [_override(k, v) for k, v in {**(spec.overrides or {}), **design}.items()]
    settings = apply_overrides(base_settings, changes)
    settings["name"] = name
    return settings


def corner_designs(spec: OptimisationSpec) -> list[dict]:
    """The designs at the corners of the design space (every bound and choice combined): a
    study checks that they build before anything runs."""
    import itertools

    axes = [[(v.key, c) for c in (v.choices or (v.low, v.high))] for v in spec.variables]
    return [dict(combo) for combo in itertools.product(*axes)]


def link_mass(settings: dict) -> float:
    """n_limbs ρ π r² L of the flexible links of a case, kg."""
    mechanism = build_case(settings).mechanism
    return (len(mechanism.limbs) * mechanism.link_material.density * mechanism.section.area
            * mechanism.link_length)


def _material(spec: OptimisationSpec, base_settings: dict, design: dict) -> str:
    return str(design.get(MATERIAL_KEY, (spec.overrides or {}).get(
        MATERIAL_KEY, base_settings["materials"]["links"])))


def _rounded(design: dict) -> dict:
    """A design with its real values at 6 significant digits (the precision of case names),
    so that a design and its case agree and duplicates are recognised."""
    return {k: (float(f"{v:.6g}") if isinstance(v, (float, np.floating)) else str(v))
            for k, v in design.items()}


def optimise(spec: OptimisationSpec, base_settings: dict,
             evaluate: Callable[[list[dict]], np.ndarray], log=None) -> xr.Dataset:
    """Search the design space with pymoo and return every evaluated design
    (:func:`designs_dataset`).

    ``evaluate`` maps a list of designs (``{dotted key: value}``) to their outputs
    (n, len(:data:`EVALUATED`)); it is called once per generation with the new designs.
    """
    from pymoo.algorithms.moo.nsga2 import RankAndCrowding
    from pymoo.core.mixed import MixedVariableGA
    from pymoo.core.problem import Problem
    from pymoo.core.variable import Choice, Real
    from pymoo.optimize import minimize

    records: dict[tuple, dict] = {}

    def outputs_of(designs: list[dict], generation: int) -> list[dict]:
        todo = [d for d in designs if tuple(d.items()) not in records]
        todo = list({tuple(d.items()): d for d in todo}.values())
        if todo:
            values = np.asarray(evaluate(todo), dtype=float).reshape(len(todo), len(EVALUATED))
            for design, row in zip(todo, values):
                material = _material(spec, base_settings, design)
                records[tuple(design.items())] = {
                    "design": design, "generation": generation, "material": material,
                    "link_mass": link_mass(design_settings(spec, base_settings, design)),
                    "allowable_stress": spec.allowable_stress[material] / spec.safety_factor,
                    **dict(zip(EVALUATED, row))}
        return [records[tuple(d.items())] for d in designs]

    class Design(Problem):
        def __init__(self):
            super().__init__(vars={v.key: (Choice(options=list(v.choices)) if v.categorical
                                           else Real(bounds=(v.low, v.high)))
                                   for v in spec.variables},
                             n_obj=len(spec.objectives), n_ieq_constr=2)
            self.generation = 0

        def _evaluate(self, X, out, *args, **kwargs):
            rows = outputs_of([_rounded(x) for x in X], self.generation)
            self.generation += 1
            if log is not None:
                feasible = [r for r in records.values()
                            if max(constraint_values(spec, r)) <= 0]
                best = (f"{min(r[spec.objectives[0]] for r in feasible):.4g}" if feasible
                        else "none feasible")
                log(f"generation {self.generation}: {len(rows)} designs, {len(records)} "
                    f"evaluated; smallest feasible {spec.objectives[0]}: {best}")
            out["F"] = np.array([[r[o] for o in spec.objectives] for r in rows])
            out["G"] = np.array([constraint_values(spec, r) for r in rows])

    kwargs = {"survival": RankAndCrowding()} if len(spec.objectives) == 2 else {}
    minimize(Design(), MixedVariableGA(pop_size=spec.population, **kwargs),
             ("n_gen", spec.generations), seed=spec.seed, verbose=False)
    ds = designs_dataset(spec, list(records.values()))
    ds.attrs["base_link_mass"] = link_mass(design_settings(spec, base_settings, {}))
    return ds


def constraint_values(spec: OptimisationSpec, record: dict) -> list[float]:
    """The normalised constraints g ≤ 0 of an evaluated design: stress, frequency."""
    return [record["peak_stress"] / record["allowable_stress"] - 1.0,
            1.0 - record["lowest_first_frequency"] / spec.min_first_frequency
            if spec.min_first_frequency > 0 else -1.0]


def pareto_mask(F: np.ndarray) -> np.ndarray:
    """Which rows of F (n, m) no other row dominates (≤ in all objectives, < in one)."""
    F = np.asarray(F, dtype=float)
    keep = np.ones(len(F), dtype=bool)
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def chosen_index(F: np.ndarray, front: np.ndarray) -> int:
    """The chosen design among the rows of ``F`` on the ``front``: with one objective the
    smallest; with two the knee, nearest to the ideal point in objectives scaled to [0, 1]
    over the front."""
    index = np.flatnonzero(front)
    G = F[index]
    if G.shape[1] == 1:
        return int(index[np.argmin(G[:, 0])])
    span = np.ptp(G, axis=0)
    scaled = (G - G.min(axis=0)) / np.where(span > 0, span, 1.0)
    return int(index[np.argmin(np.hypot(*scaled.T))])


def designs_dataset(spec: OptimisationSpec, records: list[dict]) -> xr.Dataset:
    """Every evaluated design: its variables, outputs, constraints, feasibility, whether it is
    on the Pareto front of the feasible designs, and which one is chosen."""
    n = len(records)
    G = np.array([constraint_values(spec, r) for r in records]).reshape(n, 2)
    feasible = np.all(G <= 0, axis=1)
    F = np.array([[r[o] for o in spec.objectives] for r in records]).reshape(n, -1)
    front = np.zeros(n, dtype=bool)
    if feasible.any():
        front[feasible] = pareto_mask(F[feasible])
    chosen = chosen_index(F, front) if front.any() else -1
    data = {}
    for v in spec.variables:
        values = [r["design"][v.key] for r in records]
        data[v.name] = ("design", np.array(values, dtype=str if v.categorical else float),
                        {"long_name": v.long_name, "dotted_key": v.key,
                         **({"choices": " ".join(v.choices)} if v.categorical else
                            {"units": v.units, "search_range": [v.low, v.high]})})
    quantities = {"link_mass": OBJECTIVES["link_mass"],
                  **{o: OUTPUTS[o][2:] for o in EVALUATED},
                  "allowable_stress": ("Pa", ("allowable stress of the link material over the "
                                             "safety factor"))}
    for name, (units, long_name) in quantities.items():
        data[name] = ("design", np.array([r[name] for r in records], dtype=float),
                      {"units": units, "long_name": long_name})
    data["stress_constraint"] = ("design", G[:, 0], {
        "units": "1", "long_name": "peak stress / allowable stress - 1 (feasible <= 0)"})
    data["frequency_constraint"] = ("design", G[:, 1], {
        "units": "1", "long_name": "1 - lowest first frequency / its limit (feasible <= 0)"})
    data["feasible"] = ("design", feasible.astype(np.int8), {
        "units": "1", "long_name": "design satisfies every constraint (1) or not (0)"})
    data["pareto"] = ("design", front.astype(np.int8), {
        "units": "1", "long_name": "design on the Pareto front of the feasible designs"})
    data["generation"] = ("design", np.array([r["generation"] for r in records], dtype=np.int32),
                          {"units": "1", "long_name": "generation that evaluated the design"})
    data["link_material_name"] = ("design", np.array([r["material"] for r in records], dtype=str),
                                  {"long_name": "link material"})
    return xr.Dataset(data, coords={"design": ("design", np.arange(n),
                                               {"long_name": "evaluated design"})},
                      attrs={"title": "Design optimisation",
                             "method": ("pymoo MixedVariableGA" + (
                                 " with NSGA-II survival (rank and crowding distance)"
                                 if len(spec.objectives) == 2 else "")),
                             "objectives": " ".join(spec.objectives),
                             "chosen_design": int(chosen),
                             "safety_factor": spec.safety_factor,
                             "min_first_frequency": spec.min_first_frequency,
                             "min_first_frequency_units": "Hz",
                             "population": spec.population, "generations": spec.generations,
                             "seed": spec.seed})


def chosen_design(ds: xr.Dataset) -> dict | None:
    """The chosen design of an optimisation dataset as ``{dotted key: value}``; None when no
    design is feasible."""
    k = int(ds.attrs["chosen_design"])
    if k < 0:
        return None
    out = {}
    for da in ds.data_vars.values():
        if "dotted_key" in da.attrs:
            value = da.values[k]
            out[da.attrs["dotted_key"]] = str(value) if da.dtype.kind in "US" else float(value)
    return out
