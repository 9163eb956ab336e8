"""Design optimisation (elastokin.study.optimisation): the optimiser against a brute-force grid
search through the same model, the Pareto front against its definition, the configuration's
errors."""

import itertools
import warnings
from pathlib import Path

import numpy as np
import pytest

from elastokin.errors import ConfigError
from elastokin.study import optimisation as opt
from elastokin.study.spec import load_study

TINY = Path(__file__).parents[1] / "config" / "tiny.yaml"


@pytest.fixture(scope="module")
def base_settings():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_study(TINY).base_settings


def spec_of(base_settings, **changes):
    config = {
        "variables": {
            "section.radius": {"range": [0.010, 0.022], "name": "link_radius", "units": "m"},
            "materials.links": {"choices": ["steel", "aluminium"], "name": "link_material"}},
        "objectives": ["link_mass"],
        "constraints": {"allowable_stress": {"steel": 2.35e8, "aluminium": 2.76e8},
                        "safety_factor": 2.0, "min_first_frequency": 40.0},
        "population": 10, "generations": 25, "seed": 3}
    config.update(changes)
    return opt.optimisation_spec(config, base_settings)


def test_the_optimiser_finds_the_grid_searchs_design(base_settings):
    """Minimise the link mass over (radius, material) with f1 >= 40 Hz along the (short) path,
    through the solver. Truth: a brute-force search of the same model on a grid of radii 1 mm
    apart for each material. The mass grows with the radius and f1 with it, so the optimum sits
    on the frequency constraint: the genetic algorithm's radius must be within one grid spacing
    of the grid's best feasible radius, with the same material, and no heavier than it."""
    from elastokin.pipeline import design_outputs

    spec = spec_of(base_settings)

    def evaluate(designs):
        return design_outputs([opt.design_settings(spec, base_settings, d) for d in designs])

    radii = np.round(np.arange(0.010, 0.0221, 0.001), 6)
    grid = [{"section.radius": float(r), "materials.links": m}
            for m, r in itertools.product(("steel", "aluminium"), radii)]
    values = evaluate(grid)
    masses = [opt.link_mass(opt.design_settings(spec, base_settings, d)) for d in grid]
    feasible = [k for k, row in enumerate(values)
                if row[2] >= spec.min_first_frequency and row[1] <= 2.35e8 / 2.0]
    best = min(feasible, key=lambda k: masses[k])

    ds = opt.optimise(spec, base_settings, evaluate)
    found = opt.chosen_design(ds)
    assert found["materials.links"] == grid[best]["materials.links"]
    assert abs(found["section.radius"] - grid[best]["section.radius"]) <= 0.001 + 1e-9
    assert ds["link_mass"].values[ds.attrs["chosen_design"]] <= masses[best] * (1 + 1e-9)
    # the constraint is active: the grid's next smaller radius of that material is infeasible
    assert values[best - 1][2] < spec.min_first_frequency


def closed_form(designs):
    """A stand-in for the solver: error ~ 1 / (E r^4), stress ~ 1 / r^3, f1 ~ r^2 sqrt(E / rho)
    (a beam's scaling laws), in the units of the real outputs."""
    E = {"steel": 206e9, "aluminium": 70e9, "copper": 110e9}
    rho = {"steel": 7850.0, "aluminium": 2700.0, "copper": 8900.0}
    out = []
    for d in designs:
        r, m = d["section.radius"], d["materials.links"]
        out.append([3e-5 * 206e9 / E[m] * (0.02 / r) ** 4, 6e6 * (0.02 / r) ** 3,
                    90.0 * (r / 0.02) ** 2 * np.sqrt(E[m] / rho[m] / (206e9 / 7850.0))])
    return np.array(out)


def test_the_pareto_front_is_the_non_dominated_feasible_set(base_settings):
    """Two objectives on the closed form: every design marked on the front is feasible and no
    evaluated feasible design dominates it; every feasible design off the front is dominated
    (the definition of a Pareto front, checked pairwise). The chosen design is on the front."""
    spec = spec_of(base_settings, objectives=["link_mass", "peak_displacement_error"],
                   population=12, generations=6)
    ds = opt.optimise(spec, base_settings, closed_form)
    F = np.column_stack([ds["link_mass"].values, ds["peak_displacement_error"].values])
    feasible = ds["feasible"].values == 1
    front = ds["pareto"].values == 1
    assert front.sum() >= 5 and np.all(feasible[front])
    for i in np.flatnonzero(feasible):
        dominated = np.any(np.all(F[feasible] <= F[i], axis=1)
                           & np.any(F[feasible] < F[i], axis=1))
        assert dominated == (not front[i])
    assert front[ds.attrs["chosen_design"]]
    # feasibility follows the constraints' definitions
    f1 = ds["lowest_first_frequency"].values
    stress = ds["peak_stress"].values
    allowed = np.where(ds["link_material"].values == "steel", 2.35e8, 2.76e8) / 2.0
    np.testing.assert_array_equal(feasible, (f1 >= 40.0) & (stress <= allowed))


def test_pareto_mask_and_knee():
    """A hand-made set: (1, 3), (2, 2), (3, 1) are mutually non-dominated, (3, 3) and (2, 2.5)
    are dominated by (2, 2); the knee of the front (scaled to [0, 1]) is (2, 2)."""
    F = np.array([[1, 3], [2, 2], [3, 1], [3, 3], [2, 2.5]], dtype=float)
    front = opt.pareto_mask(F)
    np.testing.assert_array_equal(front, [True, True, True, False, False])
    assert opt.chosen_index(F, front) == 1
    assert opt.chosen_index(F[:, :1], front) == 0


def test_no_feasible_design_is_said_not_hidden(base_settings):
    """A frequency limit no design reaches: nothing is chosen, and computing the chosen design
    is a one-line error."""
    spec = spec_of(base_settings, constraints={
        "allowable_stress": {"steel": 2.35e8, "aluminium": 2.76e8},
        "min_first_frequency": 1e6}, population=4, generations=1)
    ds = opt.optimise(spec, base_settings, closed_form)
    assert ds["feasible"].sum() == 0 and opt.chosen_design(ds) is None


@pytest.mark.parametrize("changes, message", [
    ({"variables": {"section.radius": {"range": [0.02, 0.01]}}},
     "optimisation.variables.section.radius.range: expected [low, high] with low < high"),
    ({"variables": {"materials.links": {"choices": ["steel", "unobtainium"]}}},
     "unknown material 'unobtainium'"),
    ({"constraints": {"allowable_stress": {"steel": 2.35e8}}},
     ("optimisation.constraints.allowable_stress: expected a value for the link material "
     "'aluminium'")),
    ({"objectives": ["cost"]}, "optimisation.objectives: expected one or two of"),
])
def test_configuration_errors_name_the_key(base_settings, changes, message):
    with pytest.raises(ConfigError, match=None) as info:
        spec_of(base_settings, **changes)
    assert message in str(info.value)


def test_spec_round_trips_through_plain_data(base_settings):
    spec = spec_of(base_settings)
    assert opt.spec_from_dict(opt.spec_as_dict(spec)) == spec


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_optimiser_reaches_the_closed_form_optimum(base_settings, seed):
    """On the closed form, the lightest design with f1 >= 40 Hz is aluminium at the radius
    where 90 (r / 0.02)^2 sqrt((E/rho) / (E/rho)_steel) = 40 Hz, r = 13.374 mm (steel would
    need 13.333 mm at 2.9 times the density). The optimiser, from three seeds, lands within
    0.2 mm of it: the GA's precision on an active constraint with this budget (10 x 25)."""
    E_rho = 70e9 / 2700 / (206e9 / 7850)
    r_exact = 0.02 * np.sqrt(40.0 / 90.0 / np.sqrt(E_rho))
    ds = opt.optimise(spec_of(base_settings, seed=seed), base_settings, closed_form)
    found = opt.chosen_design(ds)
    assert found["materials.links"] == "aluminium"
    assert abs(found["section.radius"] - r_exact) < 2e-4


def test_the_report_chapter_reads_the_designs_dataset(base_settings, tmp_path):
    """The dataset round-trips through netCDF and the report's chapter states the searched
    domain as configured, the counts and the chosen design, last in its table."""
    from elastokin.io.netcdf import read_dataset, write_dataset
    from elastokin.present.report.document import optimisation_context

    spec = spec_of(base_settings, objectives=["link_mass", "peak_displacement_error"],
                   population=8, generations=2)
    ds = read_dataset(write_dataset(opt.optimise(spec, base_settings, closed_form),
                                    tmp_path / "designs.nc"))
    context = optimisation_context({"dataset": ds})
    assert [v["domain"] for v in context["variables"]] == ["10 mm – 22 mm", "steel, aluminium"]
    assert context["n_designs"] == ds.sizes["design"] and context["n_front"] >= 1
    k = ds.attrs["chosen_design"]
    assert context["chosen"]["mass"] == f"{float(ds['link_mass'][k]):.2f} kg"
