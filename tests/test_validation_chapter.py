"""The report's validation chapter: the datasets of validation/crosscheck.py (OpenSees cross-check,
convergence studies, balances), their figures and the chapter of the report, on small sizes.

Truths: the tolerances are those the test suite asserts (tests/test_opensees.py,
tests/test_convergence.py, read here from their source so that the two cannot drift apart); the
poses are those of tests/test_opensees.py; the observed order of a sequence built with a known
rate is that rate.
"""

import ast
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from elastokin.io.netcdf import read_dataset, write_dataset
from elastokin.model.settings import read_settings
from elastokin.present.validation_figures import equation_tolerances
from elastokin.solve.case import ModelValidityWarning
from elastokin.validation import convergence as cv
from elastokin.validation import crosscheck as cc
from elastokin.validation import opensees_model as vm

ROOT = Path(__file__).parents[1]
SETTINGS = read_settings(ROOT / "config" / "reference.yaml")


def _function_source(path: Path, name: str) -> str:
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name == name:
            return ast.get_source_segment(path.read_text(), node)
    raise AssertionError(f"{name} not in {path}")


# the literal each test asserts its tolerance with
_ASSERTED = {"matrices": "< 1e-12", "same_mesh": "rtol=1e-10", "richardson_4": "rtol=2e-6",
             "richardson_16": "rtol=5e-8", "static": "< 1e-10", "transient": "< 1e-9"}


@pytest.mark.parametrize("name", list(cc.CRITERIA))
def test_tolerances_are_the_ones_the_tests_assert(name):
    criterion = cc.CRITERIA[name]
    file, function = criterion.test.split("::")
    source = _function_source(ROOT / file, function)
    literal = _ASSERTED[name]
    assert literal in source, f"{function} does not assert {literal}"
    assert float(literal.split("=")[-1].split("<")[-1]) == criterion.tolerance


@pytest.mark.parametrize("pose", list(vm.CIRCLE_POSES))
def test_circle_poses_are_those_of_the_opensees_model(pose):
    ours = vm.pose_structure(cc.pose_case(SETTINGS, pose, 0.002, "hermite3", 4))
    theirs = vm.pose_structure(vm.case_at_pose(vm.CIRCLE_POSES[pose], 0.002, "hermite3", 4))
    np.testing.assert_array_equal(ours.joints, theirs.joints)
    np.testing.assert_array_equal(ours.rotation, theirs.rotation)
    assert ours.radius == theirs.radius == 0.002


def test_general_pose_is_that_of_the_opensees_tests():
    # tests/test_opensees.py::_case("general"): B at (0.93, -0.14, z), z = -(R b_1)_z
    b1 = np.array([-0.3, 0.0, 0.0])
    z = -(vm.rotation_xyz(cc.GENERAL_ORIENTATION) @ b1)[2]
    theirs = vm.case_with_pose([0.93, -0.14, z], cc.GENERAL_ORIENTATION, 0.02, "hermite5", 4)
    ours = cc.pose_case(SETTINGS, "general", 0.02, "hermite5", 4)
    np.testing.assert_allclose(vm.pose_structure(ours).joints,
                               vm.pose_structure(theirs).joints, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="expected one of"):
        cc.pose_case(SETTINGS, "sideways", 0.02, "hermite5", 4)


def test_asymptotic_order_recovers_a_rate_and_stops_at_round_off():
    h = 1.0 / np.array([1, 2, 4, 8, 16, 32])
    exact = 2.0 + 0.3 * h**4
    assert cv.asymptotic_order(h, exact, floor=1e-14) == (pytest.approx(4.0, abs=1e-9), 5)
    noisy = exact + np.array([0, 0, 0, 0, 0, 5e-5])      # "round-off" above the last difference
    p, n = cv.asymptotic_order(h, noisy, floor=1e-14)
    assert n == 4 and p == pytest.approx(4.0, abs=1e-9)
    p, n = cv.asymptotic_order(h, np.full(6, 2.0), floor=1e-14)
    assert np.isnan(p) and n == 0


def test_check_verdicts():
    nan = float("nan")
    assert cv.Check("q", "", "order", 4.0, 3.5, 4.5, "1", "").verdict == "pass"
    assert cv.Check("q", "", "order", 3.0, 3.5, 4.5, "1", "").verdict == "fail"
    assert cv.Check("q", "", "spread", 1e-12, nan, 1e-9, "1", "").verdict == "pass"
    assert cv.Check("q", "", "order", nan, 3.5, 4.5, "1", "").verdict == "fail"
    assert cv.Check("q", "", "order", 0.7, nan, nan, "1", "").verdict == "info"


def _case_like(first_step_residual, later_residual, energy):
    n = 11
    residual = np.full(n, later_residual)
    residual[0] = first_step_residual
    return xr.Dataset({"equation_residual": ("time", residual)},
                      coords={"time": ("time", 1e-3 * np.arange(n))},
                      attrs={"relative_energy_residual": energy, "case": "x"})


def test_balances_leave_out_the_quasi_static_start():
    ok = _case_like(1e-4, 1e-12, 6e-8)          # the first step is not an equilibrium: not checked
    bad = _case_like(0.0, 1e-9, 2e-5)
    ds = cv.balance_summary([ok, bad], ["ok", "bad"])
    assert list(ds["case"].values) == ["ok", "bad"]
    assert list(ds["equation_verdict"].values) == ["pass", "fail"]
    assert list(ds["energy_verdict"].values) == ["pass", "fail"]
    assert float(ds["first_step_equation_residual"].sel(case="ok")) == 1e-4
    assert float(ds["max_equation_residual"].sel(case="ok")) == 1e-12
    assert float(ds["time_step"].sel(case="ok")) == pytest.approx(1e-3)
    assert ds.attrs["energy_tolerance"] == cv.ENERGY_TOLERANCE == 1e-5
    assert ds.attrs["equation_tolerance"] == cv.EQUATION_TOLERANCE == 1e-10


def _every_variable_is_labelled(ds):
    """A long name everywhere; units on every number (udunits), or, for the values of checks in
    different units, the label variable that holds them, or, for a vector of mixed components,
    their units by component (no one udunits string fits); a label has none."""
    for name, var in ds.variables.items():
        assert "long_name" in var.attrs, name
        if name in ds.data_vars and var.dtype.kind not in "OUS":
            assert ("units" in var.attrs or "units_by_component" in var.attrs
                    or "check_units" in var.attrs.get("comment", "")), name


@pytest.fixture(scope="module")
def opensees(tmp_path_factory):
    try:
        vm.import_opensees()
    except ImportError as exc:  # pragma: no cover - depends on the machine
        pytest.skip(f"OpenSeesPy cannot be imported here: {exc}")
    ds = cc.opensees_crosscheck(SETTINGS, poses=("home",), radii=(0.02,), progress=None)
    path = write_dataset(ds, tmp_path_factory.mktemp("validation") / "opensees.nc")
    return ds, path


def test_opensees_crosscheck_rows_pass_and_round_trip(opensees):
    ds, path = opensees
    assert (ds["verdict"] == "pass").all()
    assert set(ds["analysis"].values) == {"modal", "static gravity", "assembled matrices",
                                          "transient"}
    # 3 frequency comparisons, 2 x 5 static ones, 2 matrices (home), 2 x 2 transient ones
    assert ds.sizes["comparison"] == 3 + 10 + 2 + 4
    assert (ds["difference"] < ds["tolerance"]).all()
    for name in cc.CRITERIA:
        assert float(ds["criterion_tolerance"].sel(criterion=name)) == \
            cc.CRITERIA[name].tolerance
    assert ds["transient_elastokin"].sizes["step_time"] == cc.TRANSIENT_STEPS + 1
    _every_variable_is_labelled(ds)
    xr.testing.assert_identical(read_dataset(path), ds)


@pytest.fixture(scope="module")
def convergence(tmp_path_factory):
    d = tmp_path_factory.mktemp("convergence")
    mesh = cv.mesh_convergence(SETTINGS, element_counts=(1, 2, 4, 8))
    steps = cv.time_step_convergence(SETTINGS, time_steps=(2e-3, 1e-3, 5e-4, 2.5e-4),
                                     duration=0.1)
    return (mesh, write_dataset(mesh, d / "mesh.nc"), steps,
            write_dataset(steps, d / "time_step.nc"))


def test_convergence_checks_pass_at_the_theorys_orders(convergence):
    mesh, mesh_path, steps, steps_path = convergence
    for ds in (mesh, steps):
        assert set(ds["check_verdict"].values) == {"pass", "info"}
    order = mesh["first_frequency_fitted_order"]
    assert 7.0 < float(order.sel(element="hermite5")) < 9.0      # h⁸, tests/test_convergence.py
    assert 3.5 < float(order.sel(element="hermite3")) < 4.5      # h⁴
    for ds, path in ((mesh, mesh_path), (steps, steps_path)):
        _every_variable_is_labelled(ds)
        xr.testing.assert_identical(read_dataset(path), ds)


def test_validation_figures_have_labelled_axes_and_legends(opensees, convergence, tmp_path):
    from test_study import fake_case

    from elastokin.present import validation_figures as plotting

    _, opensees_path = opensees
    _, mesh_path, _, steps_path = convergence
    base = fake_case()
    n = base.sizes["time"]
    for name in ("kinetic_energy", "strain_energy", "external_work", "dissipated_energy",
                 "parametric_work", "energy_residual"):
        base[name] = ("time", np.linspace(0, 1e-3, n), {"units": "J", "long_name": name})
    base["equation_residual"] = ("time", np.full(n, 1e-12), {"units": "1"})
    sources = {"opensees": opensees_path, "mesh": mesh_path, "time_step": steps_path,
               "base_case": base}
    assert set(plotting.VALIDATION_FIGURES) == set(plotting.VALIDATION_KINDS)
    for name, info in plotting.VALIDATION_FIGURES.items():
        ds = sources[info["source"]]
        ds = read_dataset(ds) if isinstance(ds, Path) else ds
        fig = plotting.VALIDATION_KINDS[name](ds)
        for ax in fig.axes:
            if not ax.has_data():
                continue
            assert "(" in ax.get_ylabel() and ax.get_ylabel().endswith(")"), (name, ax)
            if ax.get_xlabel():
                assert ax.get_xlabel().endswith(")") or ax.get_xlabel() == "mode number", name
            if len(ax.get_lines()) > 1:
                assert ax.get_legend() is not None or any(
                    a.get_legend() is not None for a in fig.axes), name
        png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
        plotting.draw_validation_figure(name, ds, png, svg)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and b"<svg" in svg.read_bytes()[:2000]
    # all of them in one call, each dataset read once; a missing source is named
    names = list(plotting.VALIDATION_FIGURES)
    pngs = [tmp_path / "all" / f"{name}.png" for name in names]
    written = plotting.draw_validation_figures(names, sources, pngs, tolerance=1e-10)
    assert written == pngs and all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    without = {k: v for k, v in sources.items() if k != "mesh"}
    with pytest.raises(ValueError, match="got none for 'mesh'"):
        plotting.draw_validation_figures(names, without, pngs)


def test_report_chapter_shows_every_table(opensees, convergence, tmp_path):
    from elastokin.present.report.validation import validation_context

    _, opensees_path = opensees
    _, mesh_path, _, steps_path = convergence
    balances = write_dataset(cv.balance_summary([_case_like(1e-4, 1e-12, 6e-8)], ["base"]),
                             tmp_path / "balances.nc")
    chapter = validation_context({"opensees": opensees_path, "mesh": mesh_path,
                                  "time_step": steps_path, "balances": balances})
    assert chapter["counts"]["failed"] == 0
    assert chapter["counts"]["passed"] == chapter["counts"]["checked"] > 20
    rows = chapter["opensees"]["static"]
    assert {r["verdict"] for r in rows} == {"pass"}
    assert {r["tolerance"] for r in rows} == {"1e-10", "2e-06", "5e-08", "1e-12"}
    assert len(chapter["opensees"]["transient"]) == 4
    assert chapter["balances"]["rows"][0]["first"] == "1.00e-04"
    assert validation_context(None) is None


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_the_equation_tolerance_follows_the_newmark_amplification_of_round_off():
    # truth: backward stability of the Cholesky solve (Higham, Accuracy and Stability of
    # Numerical Algorithms, §10.1): its residual is ε times the effective matrix's terms, and
    # a₀ M u outweighs the stiffness of the slowest mode by κ_N = 1/(β Δt² ω₁²). The paper's
    # literal 2 mm links (f₁ ≈ 0.6 Hz, κ_N ≈ 3e6) exceed the fixed floor of 1e-10 by round-off
    # alone (measured 3.5e-9 = 5.8 ε κ_N); the 20 mm reference stays on the floor.
    import elastokin
    from elastokin.solve.dataset import to_dataset

    eps = np.finfo(float).eps
    for radius, slender in ((0.002, True), (0.02, False)):
        case = elastokin.load_case("config/reference.yaml", [
            "trajectory.duration=0.2", f"section.radius={radius}", "modal.n_instants=3"])
        # the slender links sag far beyond a linear model's range, and the solver says so
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ModelValidityWarning)
            ds = to_dataset(case, elastokin.simulate(case))
        assert any(issubclass(w.category, ModelValidityWarning) for w in caught) == slender
        row = cv.balance_summary([ds], ["x"]).isel(case=0)
        residual, kappa = float(row["max_equation_residual"]), float(row["newmark_amplification"])
        assert 1.0 < residual / (eps * kappa) < 100.0
        assert str(row["equation_verdict"].values) == "pass"
        assert (residual > cv.EQUATION_TOLERANCE) == slender
        assert (float(row["equation_tolerance"]) > cv.EQUATION_TOLERANCE) == slender
        # the energy balance figure draws the same tolerance as the verdict's
        summary = cv.balance_summary([ds], ["x"])
        assert float(equation_tolerances(summary).sel(case="x")) \
            == float(row["equation_tolerance"])
        assert float(equation_tolerances(summary.drop_vars("equation_tolerance")).sel(
            case="x")) == cv.EQUATION_TOLERANCE   # a dataset of before: the floor of all cases
        # an unbalanced equation is still caught: a residual of 1e-4 fails at any κ_N here
        bad = ds.copy()
        bad["equation_residual"] = bad["equation_residual"] * 0 + 1e-4
        assert str(cv.balance_summary([bad], ["x"])["equation_verdict"].values[0]) == "fail"
