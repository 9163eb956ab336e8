"""Every dataset the project writes is CF-1.10: a CF checker finds no error in a case, its
indicators-only form, a chunk's summary of cases, a sweep, a Sobol dataset and a workspace map, all of the tiny study's
settings (config/tiny.yaml: a 0.1 s path on a coarse mesh).

The checker is the IOOS compliance-checker (6.1, its ``cf:1.10`` suite, with the CF standard
name table it ships and the udunits of cf-units; no network). It sorts its checks by priority:
*high* are CF's requirements ("must"), *medium* and *low* its recommendations. Here an error is
a failed high-priority check; the recommendations still failed are printed, not failed on (the
dimension order T, Z, Y, X that CF recommends is not the datasets' order: time first, then
limb, axis, station …, and the readers select by name).
"""

import json

import numpy as np
import pytest
import yaml
from test_workflow import ROOT, TINY

from elastokin.io.netcdf import CONVENTIONS, read_dataset, write_dataset
from elastokin.model.config import load_case
from elastokin.pipeline import run_chunk
from elastokin.solve.workspace import workspace_map
from elastokin.study.indicators import case_indicators
from elastokin.study.sensitivity import SobolParameter, SobolSpec, analyze, sample
from elastokin.study.spec import build_study
from elastokin.study.sweeps import combine_sweep

runner = pytest.importorskip(
    "compliance_checker.runner", reason="compliance-checker is not installed (the test extra)")

SUITE = "cf:1.10"


def cf_findings(path, tmp_path) -> dict[str, list[str]]:
    """The failed checks of ``SUITE`` on ``path``, by priority (high, medium, low)."""
    runner.CheckSuite.load_all_available_checkers()
    report = tmp_path / f"{path.stem}.json"
    runner.ComplianceChecker.run_checker(str(path), [SUITE], 0, "normal",
                                         output_filename=str(report), output_format="json")
    results = json.loads(report.read_text())[SUITE]
    return {priority: sorted({f"{r['name']}: {m}" for r in results[f"{priority}_priorities"]
                              if r["value"][0] < r["value"][1] for m in r["msgs"] or ["?"]})
            for priority in ("high", "medium", "low")}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A case (stored uncompressed, the default, and with zlib), its indicators-only form, a
    sweep of two cases, a Sobol dataset and a workspace map, written by the project's writer."""
    root = tmp_path_factory.mktemp("cf")
    overrides = yaml.safe_load(TINY.read_text())["overrides"]
    study = build_study({"base_case": str(ROOT / "config" / "reference.yaml"),
                         "overrides": overrides,
                         "sweeps": {"mass": {"parameters": {"platform.mass": {
                             "values": [26.28, 36.28], "units": "kg",
                             "long_name": "platform mass"}}}}})
    names = list(study.cases)
    cases = run_chunk([study.case_settings(n) for n in names],
                      [root / f"{n}.nc" for n in names], log=lambda _: None,
                      summary=root / "summary.nc")
    zlib_settings = study.case_settings("base")
    zlib_settings["output"] = {**zlib_settings.get("output", {}), "compression": "zlib"}
    sweep = study.sweep("mass")
    out = {"case": cases[names.index("base")], "summary": root / "summary.nc",
           "case_zlib": run_chunk([zlib_settings], [root / "base_zlib.nc"], log=lambda _: None)[0]}
    out["sweep"] = write_dataset(
        combine_sweep([cases[names.index(c)] for c in sweep.cases], sweep), root / "sweep.nc")
    out["indicators"] = write_dataset(case_indicators(read_dataset(out["case"])),
                                      root / "indicators.nc")
    spec = SobolSpec(parameters=(SobolParameter("platform.mass", "platform_mass", 30, 42.5, "kg",
                                                "platform mass"),
                                 SobolParameter("section.radius", "section_radius", 0.016, 0.024,
                                                "m", "link radius")),
                     base_samples=8, outputs=("peak_displacement_error",), resamples=10)
    X = sample(spec)
    out["sobol"] = write_dataset(analyze(spec, X, X[:, :1] * 1e-6 + X[:, 1:] ** 2),
                                 root / "sobol.nc")
    case = load_case(ROOT / "config" / "reference.yaml")
    out["workspace"] = write_dataset(workspace_map(case, [0.90, 0.92], [-0.15], n_modes=2),
                                     root / "map.nc")
    return out


@pytest.mark.parametrize("kind", ["case", "case_zlib", "summary", "sweep", "indicators", "sobol",
                                  "workspace"])
def test_a_cf_checker_finds_no_error(files, kind, tmp_path):
    findings = cf_findings(files[kind], tmp_path)
    for message in findings["medium"] + findings["low"]:
        print(f"{kind}: recommendation: {message}")
    assert findings["high"] == [], "\n".join(findings["high"])


def test_the_files_say_their_conventions_and_compress(files):
    """Large arrays are deflated and shuffled, except in a case file that asks for none."""
    import netCDF4

    for kind, path in files.items():
        compressed = kind != "case"
        with netCDF4.Dataset(path) as nc:
            assert nc.getncattr("Conventions") == CONVENTIONS, kind
            for attr in ("title", "history", "source", "references"):
                assert nc.getncattr(attr), (kind, attr)
            for name, var in nc.variables.items():
                if name in nc.dimensions:
                    assert "_FillValue" not in var.ncattrs(), (kind, name)
                if getattr(var.dtype, "kind", "") == "f" and var.size * 8 >= 4096:   # str: vlen
                    filters = var.filters()
                    assert (filters["zlib"], filters["shuffle"]) == (compressed,) * 2, (kind, name)


def test_a_compressed_case_file_holds_the_same_numbers(files):
    plain, deflated = read_dataset(files["case"]), read_dataset(files["case_zlib"])
    assert plain.attrs["configuration"] != deflated.attrs["configuration"]
    for name, var in plain.variables.items():
        np.testing.assert_array_equal(var.values, deflated[name].values, err_msg=name)
    assert files["case_zlib"].stat().st_size < files["case"].stat().st_size


def test_the_sweep_keeps_the_cases_global_attributes(files):
    case, sweep = read_dataset(files["case"]), read_dataset(files["sweep"])
    shared = ("Conventions", "source", "references", "elastokin_version", "conventions",
              "element", "elements_per_link")
    assert {a: sweep.attrs[a] for a in shared} == {a: case.attrs[a] for a in shared}
    assert sweep.attrs["title"] == "elastokin KED sweep 'mass'"


def test_times_of_the_motion_read_back_in_seconds(files):
    ds = read_dataset(files["case"])
    assert ds["time"].dtype == np.float64 and ds["time"].attrs["units"] == "s"
    np.testing.assert_allclose(ds["time"].values[:3], [0.0, 1e-3, 2e-3], atol=1e-15)
    # the rotational part of each error is its own variable, in rad
    assert ds["rotation_error"].attrs["units"] == "rad"
    assert ds["displacement_error"].dims == ("time", "axis")
