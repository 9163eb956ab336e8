"""The study logic: case names, sweeps, indicators and the claims' verdicts.

Indicators and verdicts are tested on constructed datasets whose trends are known (rising,
falling, flat), so that every verdict comes out of the computation, never out of the test.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

import elastokin
from elastokin import ConfigError, load_case
from elastokin.model.config import validate_settings
from elastokin.model.settings import read_settings
from elastokin.provenance import source_digest
from elastokin.quantities import format_quantity
from elastokin.study.checks import Check, Claim, trend
from elastokin.study.claims import evaluate_claims
from elastokin.study.indicators import dynamic_share, indicator_table
from elastokin.study.names import case_name, format_value
from elastokin.study.paper import PAPER_CLAIMS
from elastokin.study.spec import (
    BASE,
    DEFAULT_CLAIM_OPTIONS,
    FIXED_CHAPTERS,
    Sweep,
    build_study,
    load_study,
    study_meta,
)
from elastokin.study.sweeps import combine_sweep

ROOT = Path(__file__).parents[1]
CONFIG = ROOT / "config"


# ---- constructed case datasets ---------------------------------------------------------------

def fake_case(displacement=1e-5, velocity=1e-6, acceleration=1e-7, stress=(5e6, 4e6, 3e6),
              f1=100.0, f1_slope=0.0, n_t=201, duration=1.0, **attrs):
    """A case dataset with constant error magnitudes (along z, no rotation), constant limb
    stresses and a first natural frequency f1 + f1_slope t; higher modes at 2, 3, ... f1."""
    t = np.linspace(0, duration, n_t)
    data = {}
    for name, rotation, value, units in (
            ("displacement_error", "rotation_error", displacement, "m"),
            ("velocity_error", "angular_velocity_error", velocity, "m/s"),
            ("acceleration_error", "angular_acceleration_error", acceleration, "m/s^2")):
        e = np.zeros((n_t, 3))
        e[:, 2] = -value
        data[name] = (("time", "axis"), e, {"units": units})
        data[rotation] = (("time", "axis"), np.zeros((n_t, 3)), {"units": "rad" + units[1:]})
        data[f"{name}_magnitude"] = (("time",), np.full(n_t, float(value)), {"units": units})
    limbs = [str(k + 1) for k in range(len(stress))]
    s = np.tile(np.asarray(stress, float), (n_t, 1))
    data["max_equivalent_stress"] = (("time", "limb"), s, {"units": "Pa"})
    tm = np.linspace(0, duration, 5)
    f = (f1 + f1_slope * tm)[:, None] * np.arange(1, 4)[None, :]
    data["natural_frequency"] = (("modal_time", "mode"), f, {"units": "Hz"})
    coords = {"time": t, "axis": ["x", "y", "z"], "limb": limbs, "modal_time": tm, "mode": [1, 2, 3]}
    return xr.Dataset(data, coords=coords, attrs={"elastokin_version": "test", **attrs})


def one_dim_sweep(key, name, values, cases=None):
    from elastokin.study.spec import Parameter

    cases = cases or [f"{name}-{v}" for v in values]
    return Sweep(name=name, mode="zip", cases=tuple(cases),
                 parameters=(Parameter(key=key, name=name, values=tuple(values)),))


def sweep_table(key, name, values, make):
    """Indicator table of a 1-D sweep whose case k is ``make(value_k)``."""
    sweep = one_dim_sweep(key, name, values)
    ds = combine_sweep([make(v) for v in values], sweep)
    return indicator_table(ds, name)


# ---- names and the study configuration ------------------------------------------------------

def test_case_names_are_clean_and_sorted():
    assert case_name({}) == BASE
    assert case_name({"platform.mass": 26.28}) == "platform_mass-26.28"
    assert case_name({"section.radius": 0.1 + 0.2}) == "section_radius-0.3"
    assert case_name({"materials.platform": "steel", "materials.links": "copper"}) == \
        "materials_links-copper__materials_platform-steel"
    assert format_value(True) == "true"
    with pytest.raises(ConfigError, match="file name"):
        format_value("steel/copper")
    with pytest.raises(ConfigError, match="file name"):
        format_value("steel+copper")          # the case schema's name holds no '+'


def test_a_sweep_of_large_numbers_makes_valid_case_names():
    # a Young's modulus written 2.06e+11 by Python made a case name that the case schema's
    # name pattern (no '+') refused
    name = case_name({"materials.custom.x.youngs_modulus": 2.06e11})
    assert name == "materials_custom_x_youngs_modulus-2.06e11"
    validate_settings({**read_settings(CONFIG / "reference.yaml"), "name": name})
    assert len({format_value(v) for v in (1e11, 1e-11, 1.0, 11.0)}) == 4


def test_reference_study_computes_every_case_once():
    study = load_study(CONFIG / "config.yaml")
    # base + 4 masses + 4 radii + 8 material combinations (aluminium on steel is the base),
    # and the sensitivity sample: 16 base samples x (6 parameters + 2)
    assert len(study.sensitivity_cases) == 16 * 8
    # the readings: each of the 17 cases at half the time step (as_configured); the steel and
    # copper platforms at fixed mass, 6 cases at both steps (aluminium is the study's own); the
    # diagonal of the materials (same_material) shares all; from rest, the literal 2 mm links
    # and the faster path, 17 cases each at both steps
    assert len(study.cases) == 17 + 16 * 8 + 17 + 2 * 6 + 0 + 3 * 2 * 17
    mass = study.sweeps["platform_mass"]
    assert mass.dims == ("platform_mass",)
    assert mass.cases[2] == BASE  # 36.28 kg is the base case
    materials = study.sweeps["materials"]
    assert materials.shape == (3, 3)
    assert materials.cases.count(BASE) == 1
    assert "materials_links-copper" in materials.cases  # aluminium platform: only links change
    assert study.sweeps["pose"].cases == (BASE,)
    assert study.case_settings("platform_mass-26.28")["platform"]["mass"] == 26.28
    assert study.case_settings("platform_mass-26.28")["name"] == "platform_mass-26.28"
    assert sorted(f.number for f in study.figures.values()) == list(range(2, 14))
    assert "fig08_stress_vs_link_diameter" in study.figures
    assert all(name.startswith(f"fig{f.number:02d}_") for name, f in study.figures.items())
    # the figures of each sweep (one workflow job each) cover every figure exactly once
    by_sweep = {name: study.sweep_figures(name) for name in study.sweeps}
    assert by_sweep["pose"] == ["fig02_errors_vs_time", "fig06_stress_vs_time",
                                "fig10_frequencies_vs_time"]
    assert sorted(f for names in by_sweep.values() for f in names) == sorted(study.figures)
    with pytest.raises(ConfigError, match="sweep 'nope' is not in the study"):
        study.sweep_figures("nope")
    # the sweep jobs: the study's own sweeps in two of about equal cases (1 + 5 + 5 against
    # 9), each reading's sweeps together; every sweep in exactly one job
    groups = study.sweep_groups
    assert groups["study.0"] == ("pose", "platform_mass", "link_radius")
    assert groups["study.1"] == ("materials",)
    assert groups["from_rest"] == tuple(s for s in study.sweeps if s.startswith("from_rest--"))
    assert sorted(s for names in groups.values() for s in names) == sorted(study.sweeps)
    assert len(groups) == 2 + len(study.readings)


@pytest.mark.parametrize("sizes, cut", [
    ([], 0), ([7], 1), ([1, 1], 1), ([1, 5, 5, 9], 3), ([9, 1, 5, 5], 2), ([10, 1, 1], 1),
    ([1, 1, 10], 2)])
def test_the_study_sweeps_are_cut_into_halves_of_closest_sums(sizes, cut):
    from elastokin.study.execution import halves

    assert halves(sizes) == cut


def base_config(**sweeps):
    return {"base_case": str(CONFIG / "reference.yaml"), "sweeps": sweeps}


def test_a_shared_case_is_one_case():
    study = build_study(base_config(
        a={"parameters": {"platform.mass": [30.0, 40.0]}},
        b={"parameters": {"platform.mass": [40.0, 36.28]}}))
    assert list(study.cases) == [BASE, "platform_mass-30", "platform_mass-40"]
    assert study.sweeps["b"].cases == ("platform_mass-40", BASE)


@pytest.mark.parametrize("sweeps, message", [
    ({"s": {"parameters": {"platform.mass": [30.0, 30.0000001]}}}, "distinct values"),
    ({"s": {"parameters": {"platform.mass": [30.0], "section.radius": [0.01, 0.02]}}},
     "equal length"),
    ({"s": {"parameters": {"platform.mass": [-1.0]}}},
     "case 'platform_mass--1': platform.mass: expected a number > 0"),
    ({"s": {"parameters": {"materials.links": ["unobtanium"]}}}, "unknown material"),
    ({"s": {"parameters": {}, "figures": [{"kind": "errors"}]}}, "needs a sweep with parameters"),
    ({"s": {"parameters": {"platform.mass": [30.0]}, "figures": [{"kind": "pie"}]}},
     "figures.0.kind: expected one of"),
    # a parameter named like a dimension of the case datasets could not be concatenated
    ({"s": {"parameters": {"platform.mass": {"values": [30.0], "name": "time"}}}},
     r"platform.mass.name: 'time' is a dimension of the case datasets"),
    ({"s": {"parameters": {"platform.mass": {"values": [30.0], "name": "case"}}}},
     r"'case' is a dimension of the case datasets \(or the sweep's case names\)"),
])
def test_bad_study_configuration_is_refused_with_its_key(sweeps, message):
    with pytest.raises(ConfigError, match=message):
        build_study(base_config(**sweeps))


def test_the_case_dimensions_are_those_of_a_case_dataset(tmp_path):
    # the names a sweep's parameter may not take (elastokin.quantities.CASE_DIMENSIONS), against
    # a real case with every optional dimension (the centre lines)
    from elastokin.quantities import CASE_DIMENSIONS

    case = load_case(CONFIG / "reference.yaml", ["trajectory.duration=0.01",
                                                 "output.centre_line_every=10"])
    assert set(elastokin.run(case).dims) == set(CASE_DIMENSIONS)


def test_a_parameter_named_like_a_case_variable_is_refused_when_the_sweep_is_combined():
    sweep = one_dim_sweep("platform.mass", "max_equivalent_stress", [30.0, 40.0])
    with pytest.raises(ConfigError, match="^sweeps.max_equivalent_stress: the parameter name "
                                          "'max_equivalent_stress' is already a variable"):
        combine_sweep([fake_case(), fake_case()], sweep)


def test_schema_defaults_are_the_package_defaults():
    schema = yaml.safe_load((ROOT / "src" / "elastokin" / "study" / "data" / "study.schema.yaml").read_text())
    claims = schema["properties"]["claims"]["properties"]
    assert {k: v["default"] for k, v in claims.items()} == DEFAULT_CLAIM_OPTIONS
    chapters = schema["properties"]["report"]["properties"]["chapters"]
    assert chapters["default"] == chapters["items"]["enum"] == list(FIXED_CHAPTERS)


@pytest.mark.parametrize("chapters, left_out", [
    (None, []), ([], list(FIXED_CHAPTERS)), (["modes"], ["validation", "model_variants"])])
def test_the_report_leaves_out_only_the_chapters_a_study_does_not_name(chapters, left_out):
    config = base_config(s={"parameters": {"platform.mass": [30.0]}})
    if chapters is not None:
        config["report"] = {"chapters": chapters}
    assert study_meta(build_study(config))["chapters_left_out"] == left_out


def test_an_unknown_report_chapter_is_refused_with_its_key():
    config = {**base_config(s={"parameters": {"platform.mass": [30.0]}}),
              "report": {"chapters": ["validaton"]}}
    with pytest.raises(ConfigError, match="report.chapters.0: expected one of 'validation', "
                                          "'modes', 'model_variants', got 'validaton'"):
        build_study(config)


def test_source_digest_separates_the_stages():
    digests = {part: source_digest(part) for part in ("solver", "study", "plotting", "report")}
    assert len(set(digests.values())) == 4
    assert source_digest("solver") == digests["solver"]


# ---- sweep datasets --------------------------------------------------------------------------

def test_product_sweep_is_a_grid_of_plain_coordinates(tmp_path):
    from elastokin.io.netcdf import read_dataset, write_dataset
    from elastokin.study.spec import Parameter

    p = Parameter("materials.platform", "platform_material", ("steel", "aluminium"))
    q = Parameter("materials.links", "link_material", ("steel", "aluminium", "copper"))
    cases = [f"{a}-{b}" for a in p.values for b in q.values]
    sweep = Sweep("materials", "product", (p, q), tuple(cases))
    data = [fake_case(displacement=1e-5 * (i + 1)) for i in range(6)]
    ds = combine_sweep(data, sweep)
    assert dict(ds["displacement_error_magnitude"].sizes) == \
        {"platform_material": 2, "link_material": 3, "time": 201}
    assert list(ds["link_material"].values) == ["steel", "aluminium", "copper"]
    assert ds["case"].sel(platform_material="aluminium", link_material="copper").item() == \
        "aluminium-copper"
    assert not any(isinstance(ix, pd.MultiIndex) for ix in ds.indexes.values())
    path = write_dataset(ds, tmp_path / "materials.nc")
    back = read_dataset(path)
    assert float(back["displacement_error_magnitude"].sel(
        platform_material="aluminium", link_material="steel").mean()) == pytest.approx(4e-5)


def _stacked_and_by_xarray(monkeypatch, data, sweep):
    """The sweep of ``data`` stacked by numpy (checked to be taken) and combined by xarray,
    both checked identical, dimension order and dtypes included."""
    from elastokin.study import sweeps

    assert sweeps.stacked_alike(data, sweep.dims, sweep.shape) is not None
    fast = combine_sweep(data, sweep)
    with monkeypatch.context() as m:
        m.setattr(sweeps, "stacked_alike", lambda *args: None)
        slow = combine_sweep(data, sweep)
    xr.testing.assert_identical(fast.assign_attrs(created=""), slow.assign_attrs(created=""))
    for name, var in slow.variables.items():
        assert (fast[name].dims, fast[name].dtype) == (var.dims, var.dtype), name
    return fast


def test_a_product_sweep_stacked_by_numpy_is_the_one_xarray_combines(monkeypatch):
    # the truth is xarray's own combine_nested of the same datasets: which coordinates gain
    # which dimensions (those along which they differ, the last first), which attributes stay
    from elastokin.study.spec import Parameter

    p = Parameter("platform.mass", "platform_mass", (26.0, 36.0), units="kg")
    q = Parameter("section.radius", "section_radius", (0.015, 0.02, 0.025), units="m")
    cases = [f"m{a}-r{b}" for a in p.values for b in q.values]
    sweep = Sweep("grid", "product", (p, q), tuple(cases))
    data = []
    for i, (mass, radius) in enumerate((a, b) for a in p.values for b in q.values):
        ds = fake_case(displacement=1e-5 * (i + 1), f1=90.0 + radius * 1e3, platform_mass_kg=mass,
                       link_radius_m=radius, link_material="steel", shared=np.arange(3.0),
                       conflicting=f"case {i}", nan=float("nan"))
        # a coordinate that differs along the radii only, one that all cases share
        data.append(ds.assign_coords(section_area=np.pi * radius ** 2, gravity=9.81))
    fast = _stacked_and_by_xarray(monkeypatch, data, sweep)
    assert fast["section_area"].dims == ("section_radius",) and fast["gravity"].dims == ()
    assert "conflicting" not in fast.attrs and fast.attrs["shared"].tolist() == [0, 1, 2]


def test_a_zip_sweep_stacked_by_numpy_is_the_one_xarray_concatenates(monkeypatch):
    # parameters varied together: one dimension, xarray's concat the truth
    sweep = one_dim_sweep("platform.mass", "platform_mass", [26.0, 31.0, 36.0])
    data = [fake_case(displacement=1e-5 * m, platform_mass_kg=m, link_material="steel",
                      conflicting=f"case {m}").assign_coords(gravity=9.81)
            for m in (26.0, 31.0, 36.0)]
    fast = _stacked_and_by_xarray(monkeypatch, data, sweep)
    assert fast["case"].dims == ("platform_mass",) and fast["gravity"].dims == ()


def test_a_sweep_of_cases_unlike_each_other_is_combined_by_xarray(monkeypatch):
    # the cases of other path lengths do not stack: xarray joins their times (outer join)
    from elastokin.study import sweeps

    sweep = one_dim_sweep("trajectory.duration", "duration", [1.0, 2.0])
    sweep = Sweep("duration", "product", sweep.parameters, sweep.cases)
    data = [fake_case(n_t=201, duration=1.0), fake_case(n_t=401, duration=2.0)]
    assert sweeps.stacked_alike(data, sweep.dims, sweep.shape) is None
    ds = combine_sweep(data, sweep)
    assert ds.sizes["time"] == 401 and np.isnan(ds["displacement_error_magnitude"][0, -1])


# ---- indicators ------------------------------------------------------------------------------

def test_indicators_of_known_signals():
    ds = fake_case(displacement=2e-5, stress=(6e6, 1e6), f1=90.0, f1_slope=20.0)
    ramp = np.linspace(0.0, 2.0, ds.sizes["time"])  # mean 1, max 2, rms sqrt(4/3)
    ds["velocity_error_magnitude"] = ("time", ramp, {"units": "m/s"})
    table = indicator_table(combine_sweep([ds], Sweep("pose", "zip", (), (BASE,))), "pose")

    def value(q, s, limb=""):
        return table.query("quantity == @q and statistic == @s and limb == @limb")["value"].item()

    assert value("displacement_error", "mean") == pytest.approx(2e-5)
    assert value("displacement_error", "rms") == pytest.approx(2e-5)
    assert value("velocity_error", "mean") == pytest.approx(1.0)
    assert value("velocity_error", "max") == pytest.approx(2.0)
    assert value("velocity_error", "rms") == pytest.approx(np.sqrt(4 / 3), rel=1e-2)
    assert value("equivalent_stress", "max", "1") == pytest.approx(6e6)
    assert value("equivalent_stress", "mean", "2") == pytest.approx(1e6)
    assert value("first_natural_frequency", "min") == pytest.approx(90.0)
    assert value("first_natural_frequency", "max") == pytest.approx(110.0)
    assert set(table["case"]) == {BASE}


def test_dynamic_share_tells_sag_from_vibration():
    t = np.linspace(0, 1, 5001)
    slow = 1e-5 * (1 + 0.2 * np.sin(2 * t))            # a sag that changes with the pose
    fast = 1e-8 * np.sin(2 * np.pi * 100 * t)          # a vibration at f1 = 100 Hz
    datasets = []
    for d in (slow, slow + fast):
        ds = fake_case(n_t=len(t), f1=100.0)
        disp = np.zeros((len(t), 3))
        disp[:, 2] = d
        ds["displacement_error"] = (("time", "axis"), disp)
        ds["velocity_error"] = (("time", "axis"), np.gradient(disp, t, axis=0))
        ds["acceleration_error"] = (("time", "axis"),
                                    np.gradient(np.gradient(disp, t, axis=0), t, axis=0))
        datasets.append(ds)
    sweep = one_dim_sweep("damping.ratios.0", "vibration", [0.0, 1.0])
    v_share, a_share = dynamic_share(combine_sweep(datasets, sweep))
    assert v_share.values[0] < 0.01 and a_share.values[0] < 0.05       # quasi-static
    assert v_share.values[1] > 0.1 and a_share.values[1] > 0.5         # vibration dominates


# ---- trends and claims -----------------------------------------------------------------------

@pytest.mark.parametrize("y, direction", [
    ([1.0, 2.0, 3.0, 4.0], "rising"),
    ([4.0, 3.9, 3.0, 1.0], "falling"),
    ([2.0, 2.001, 1.999, 2.0], "flat"),
    ([1.0, 3.0, 2.0, 4.0], "rising"),       # not monotonic, but the fitted slope rises
])
def test_trend_direction(y, direction):
    result = trend([1, 2, 3, 4], y, flat_tolerance=0.01)
    assert result["direction"] == direction


MASSES = [26.28, 31.28, 36.28, 41.28, 46.28]


def mass_table(displacement, velocity, acceleration, stress, f1):
    """A platform-mass sweep whose indicators follow the given functions of the mass."""
    return sweep_table("platform.mass", "platform_mass", MASSES, lambda m: fake_case(
        displacement=displacement(m), velocity=velocity(m), acceleration=acceleration(m),
        stress=stress(m), f1=f1(m)))


def verdicts(table, sweeps, claims=None):
    return {r.claim.number: r for r in evaluate_claims(table, sweeps, claims=claims)}


MASS_SWEEP = {"platform_mass": {"platform_mass": "platform.mass"}}


def test_a_sweep_of_one_case_tests_no_claim_on_its_parameters():
    # one platform mass: no trend to see. Before, the check said "flat" and the paper's claim 1
    # (displacement rises with the mass) was "not reproduced", a verdict on nothing
    table = sweep_table("platform.mass", "platform_mass", [36.28], lambda m: fake_case(
        displacement=1e-5 * m, velocity=1e-3 / m, acceleration=1e-3 / m,
        stress=(1e5 * m, 5e4 * m, 1e4 * m), f1=1000 / np.sqrt(m)))
    r = verdicts(table, MASS_SWEEP)
    assert r[1].verdict == "not tested"
    assert all(c.measured.startswith("not tested: the sweep 'platform_mass' has one case")
               for c in r[1].checks)


def test_claims_follow_the_measured_trends():
    def rising(m):
        return 1e-5 * m

    def falling(m):
        return 1e-3 / m

    def flat(m):
        return 5e-6

    # the paper's trends: displacement rises, velocity and acceleration fall, f1 falls
    table = mass_table(rising, falling, falling, lambda m: (1e5 * m, 5e4 * m, 1e4 * m),
                       lambda m: 1000 / np.sqrt(m))
    r = verdicts(table, MASS_SWEEP)
    assert r[1].verdict == "reproduced"
    assert r[5].verdict == "reproduced"
    assert r[9].verdict == "reproduced"
    assert r[2].verdict == "not tested"  # no radius sweep
    assert r[2].checks[0].measured.startswith("not tested")

    # velocity and acceleration errors that rise with the mass, a flat frequency
    table = mass_table(rising, rising, flat, lambda m: (1e5 * m, 5e4 * m, 1e4 * m),
                       lambda m: 100.0)
    r = verdicts(table, MASS_SWEEP)
    assert r[1].verdict == "not reproduced"
    assert [c.passed for c in r[1].checks] == [True, False, False]
    assert "rising" in r[1].checks[1].measured and "flat" in r[1].checks[2].measured
    assert r[1].reason  # derived from the table, not empty
    assert r[9].verdict == "not reproduced"
    assert "flat" in r[9].checks[0].measured

    # one limb whose stress falls with the mass breaks claim 5
    table = mass_table(rising, falling, falling, lambda m: (1e5 * m, 5e4 * m, 1e8 / m),
                       lambda m: 1000 / np.sqrt(m))
    r = verdicts(table, MASS_SWEEP)
    assert r[5].verdict == "not reproduced"
    assert "limb 3" in r[5].checks[0].measured


def materials_table(f1, displacement=lambda p, lk: 1e-5, stress=lambda p, lk: (5e6, 4e6)):
    from elastokin.study.spec import Parameter

    names = ("steel", "aluminium", "copper")
    p = Parameter("materials.platform", "platform_material", names)
    q = Parameter("materials.links", "link_material", names)
    combos = [(a, b) for a in names for b in names]
    sweep = Sweep("materials", "product", (p, q), tuple(f"{a}-{b}" for a, b in combos))
    ds = combine_sweep([fake_case(f1=f1(a, b), displacement=displacement(a, b),
                                  stress=stress(a, b)) for a, b in combos], sweep)
    return indicator_table(ds, "materials")


MATERIALS_SWEEP = {"materials": {"platform_material": "materials.platform",
                                 "link_material": "materials.links"}}


def test_material_claims_by_argmax_and_argmin():
    # highest with steel on steel, lowest with copper links: claim 10 holds
    def paper(platform, links):
        return 100.0 + 10 * (platform == "steel") + 10 * (links == "steel") \
            - 20 * (links == "copper")

    r = verdicts(materials_table(paper), MATERIALS_SWEEP)
    assert r[10].verdict == "reproduced"
    assert r[7].verdict == "reproduced"  # stress identical across materials

    # a light platform gives the highest frequency: claim 10 fails on its first check
    def light(platform, links):
        return {"aluminium": 100.0, "steel": 60.0, "copper": 55.0}[platform] - \
            (links == "aluminium") * 20

    r = verdicts(materials_table(light, stress=lambda p, lk: (5e6 * (2 if p == "steel" else 1),
                                                               4e6)), MATERIALS_SWEEP)
    assert r[10].verdict == "not reproduced"
    assert [c.passed for c in r[10].checks] == [False, False]
    assert "aluminium" in r[10].checks[0].measured
    assert r[7].verdict == "not reproduced"
    assert r[7].reason


def test_stress_claim_on_limb_one():
    ds = fake_case(stress=(5.8e6, 4.3e6, 3.0e6))
    table = indicator_table(combine_sweep([ds], Sweep("pose", "zip", (), (BASE,))), "pose")
    r = verdicts(table, {"pose": {}})
    assert r[4].verdict == "reproduced"
    assert "5.8 MPa" in r[4].checks[1].measured
    ds = fake_case(stress=(3.0e6, 4.3e6, 3.0e6))
    table = indicator_table(combine_sweep([ds], Sweep("pose", "zip", (), (BASE,))), "pose")
    r = verdicts(table, {"pose": {}})
    assert r[4].verdict == "not reproduced"
    assert [c.passed for c in r[4].checks] == [False, False]


def test_pose_claim_needs_a_varying_frequency():
    for slope, verdict in ((20.0, "reproduced"), (0.0, "not reproduced")):
        ds = fake_case(f1=90.0, f1_slope=slope)
        table = indicator_table(combine_sweep([ds], Sweep("pose", "zip", (), (BASE,))), "pose")
        assert verdicts(table, {"pose": {}})[8].verdict == verdict


def test_a_claim_is_data():
    claim = Claim(99, 3, "velocity error falls with the mass", (
        Check("falls", "trend", ("platform.mass",), "velocity_error", "mean", "falling"),))
    table = mass_table(lambda m: 1e-5, lambda m: 1e-3 / m, lambda m: 1e-7,
                       lambda m: (1e6, 1e6, 1e6), lambda m: 100.0)
    (result,) = evaluate_claims(table, MASS_SWEEP, claims=[claim])
    assert result.verdict == "reproduced"
    assert len(PAPER_CLAIMS) == 11
    assert [c.number for c in PAPER_CLAIMS] == list(range(1, 12))


def test_format_quantity():
    assert format_quantity(2.5e-5, "m") == "25 µm"
    assert format_quantity(5.819e6, "Pa") == "5.82 MPa"
    assert format_quantity(1.7e-5, "m/s^2") == "17 µm/s²"


def test_run_study_without_snakemake(tmp_path):
    from elastokin.pipeline import run_study

    out = run_study(CONFIG / "tiny.yaml", tmp_path / "results", n_jobs=1, figures=False,
                    report=False)
    names = sorted(p.name for p in (tmp_path / "results" / "cases").iterdir())
    assert [n for n in names if not n.startswith("sobol-")] == \
        ["base.nc", "materials_links-aluminium.nc", "platform_mass-26.28.nc"]
    assert len(names) == 3 + 32                              # and the sensitivity sample
    assert (tmp_path / "results" / "sensitivity" / "sobol.nc").is_file()
    verdict = {r.claim.number: r.verdict for r in out["claims"]}
    assert verdict[4] == "reproduced"       # 5.8 MPa on limb 1 from the first step on
    assert verdict[2] == "not tested"       # the tiny study has no radius sweep
    table = pd.read_csv(out["indicators"])
    assert set(table["sweep"]) == {"pose", "platform_mass", "link_material"}
