"""End to end: the Snakemake workflow on the tiny study (config/tiny.yaml) in a scratch directory
(`snakemake -d`), then the same call again, which must find nothing to do; and a failing case,
which stops only its dependants and leaves its own error in its log."""

import re
import zlib

import pytest
import xarray as xr
import yaml
from conftest import ROOT, SNAKEMAKE, TINY, run_snakemake

from elastokin import provenance
from elastokin.io.netcdf import read_dataset, write_dataset
from elastokin.present.report.document import REPORTED_STAGES
from elastokin.present.report.tables import TABLE_CASES, breakable
from elastokin.present.validation_figures import VALIDATION_FIGURES
from elastokin.study.spec import load_study
from elastokin.validation.convergence import balance_summary

pytestmark = pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake is not installed")


def snakemake(workdir, configfile, *targets, check=True):
    return run_snakemake(workdir, configfile, "--cores", "2", *targets, check=check)


@pytest.fixture(scope="module")
def tiny(tiny_local):
    workdir, first = tiny_local                     # the session's run (conftest.py)
    again = snakemake(workdir, TINY)
    return workdir, first, again, load_study(TINY)


def test_every_expected_file_exists(tiny):
    workdir, _, _, study = tiny
    results = workdir / "results"
    expected = [results / "cases" / f"{c}.nc" for c in study.cases]
    expected += [results / "sweeps" / f"{s}.nc" for s in study.sweeps]
    expected += [results / "tables" / "indicators" / f"{s}.csv" for s in study.sweeps]
    expected += [results / "tables" / f for f in ("indicators.csv", "claims.csv", "claims.json")]
    expected += [results / "figures" / f"{f}.{ext}" for f in study.figures for ext in ("png", "svg")]
    expected += [results / "report" / "report.html", results / "report" / "report.pdf"]
    expected += [results / "validation" / f"{name}.nc" for name in
                 ("opensees", "mesh_convergence", "time_step_convergence", "balances")]
    expected += [results / "validation" / f"{f}.{ext}" for f in VALIDATION_FIGURES
                 for ext in ("png", "svg")]
    expected += [results / "sensitivity" / "sobol.nc", results / "tables" / "sobol_ranking.csv",
                 results / "figures" / "sensitivity.png", results / "figures" / "sensitivity.svg"]
    expected += [results / "workspace" / "map.nc", results / "figures" / "workspace_map.png",
                 results / "figures" / "workspace_map.svg"]
    expected += [results / "modes" / "base.nc", results / "figures" / "mode_shapes.png",
                 results / "figures" / "mode_shapes.svg"]
    expected += [results / "chunks" / f"{chunk}.nc" for chunk in study.chunks]
    missing = [str(p.relative_to(workdir)) for p in expected if not p.is_file()]
    assert not missing
    # base, one more mass, one more link material, and the sensitivity sample's 8 x (2 + 2)
    assert len(study.cases) == 3 + 32 and len(study.sensitivity_cases) == 32


def test_sweeps_have_their_parameter_as_a_dimension(tiny):
    workdir, *_ = tiny
    mass = read_dataset(workdir / "results" / "sweeps" / "platform_mass.nc")
    assert list(mass["platform_mass"].values) == [26.28, 36.28]
    assert mass["platform_mass"].attrs["units"] == "kg"
    assert mass["displacement_error"].dims == ("platform_mass", "time", "axis")
    assert mass["rotation_error"].attrs["units"] == "rad"
    assert list(mass["case"].values) == ["platform_mass-26.28", "base"]
    links = read_dataset(workdir / "results" / "sweeps" / "link_material.nc")
    assert list(links["link_material"].values) == ["steel", "aluminium"]
    assert "link_material" in links["max_equivalent_stress"].dims
    pose = read_dataset(workdir / "results" / "sweeps" / "pose.nc")
    assert pose.attrs["sweep"] == "pose" and pose.sizes["time"] == 101


def test_figures_are_images(tiny):
    workdir, _, _, study = tiny
    for name in study.figures:
        png = (workdir / "results" / "figures" / f"{name}.png").read_bytes()
        svg = (workdir / "results" / "figures" / f"{name}.svg").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000, name
        assert b"<svg" in svg[:2000] and len(svg) > 10_000, name


def test_report_holds_every_figure_and_the_claims(tiny):
    workdir, _, _, study = tiny
    html = (workdir / "results" / "report" / "report.html").read_text()
    for name in study.figures:
        assert f'id="{name}"' in html
    for name in VALIDATION_FIGURES:
        assert f'id="validation_{name}"' in html
    assert html.count('src="data:image/png;base64,') == len(study.figures) + len(
        VALIDATION_FIGURES) + 3         # and the sensitivity, workspace and mode-shape figures
    assert 'id="sensitivity"' in html and 'id="workspace"' in html
    # self-contained: no external image, link, stylesheet, font or import; every internal link
    # (the table of contents) lands on an element of the page
    assert not re.search(r'(src|href)="(https?:)?//', html)
    assert not re.search(r"<link\b|@import|url\(\s*['\"]?(https?:)?//", html)
    ids = set(re.findall(r'id="([^"]+)"', html))
    targets = set(re.findall(r'href="#([^"]+)"', html))
    assert targets and targets <= ids, targets - ids
    assert 'id="robot-modes"' in html and 'id="mode_shapes"' in html
    assert 'id="claims"' in html
    for verdict in ("reproduced", "not tested"):
        assert f">{verdict}</td>" in html
    assert html.count('class="verdict') == 11
    claims = yaml.safe_load((workdir / "results" / "tables" / "claims.json").read_text())
    assert [c["number"] for c in claims] == list(range(1, 12))
    # the provenance section shows the source digests of the package that made the report
    # (handed over by the workflow, not read again by the report job)
    for stage, digest in provenance.source_digests(REPORTED_STAGES).items():
        assert f"source digest: {stage}</td><td><code>{digest[:16]}</code>" in html
    pdf = (workdir / "results" / "report" / "report.pdf").read_bytes()
    assert pdf[:5] == b"%PDF-"
    assert pdf_pages(pdf) >= 3


def test_the_pdf_is_the_same_file_when_made_again_from_its_html(tiny, tmp_path):
    """Reproducible PDF: the report's HTML rendered again in this process gives the workflow's
    PDF byte for byte. WeasyPrint subsets the fonts with harfbuzz where libharfbuzz-subset is
    installed; its fallback, fontTools, gave files that differ from one process to the next.
    And it is the file WeasyPrint makes alone."""
    ffi = pytest.importorskip("weasyprint.text.ffi")
    if ffi.harfbuzz_subset is None:
        pytest.skip("libharfbuzz-subset is not installed (Debian: libharfbuzz-subset0), so "
                    "WeasyPrint subsets the fonts with fontTools")
    import weasyprint

    from elastokin.present.report.document import write_pdf

    report = tiny[0] / "results" / "report"
    html = (report / "report.html").read_text()
    again = write_pdf(html, tmp_path / "again.pdf")
    assert again.read_bytes() == (report / "report.pdf").read_bytes()
    # the figures embedded as they are (elastokin.present.report.pdf) leave it WeasyPrint's
    # own file: the same bytes as WeasyPrint's re-encoding of every image
    assert weasyprint.HTML(string=html).write_pdf() == again.read_bytes()


def test_validation_chapter_at_the_tiny_sizes_passes(tiny):
    """The tiny study's validation targets: OpenSees at one pose and section, the small mesh and
    step studies, the balances of its three cases; every check passes and the report says so."""
    workdir, _, _, study = tiny
    results = workdir / "results" / "validation"
    opensees = read_dataset(results / "opensees.nc")
    assert list(opensees["pose"].values) == ["home"]
    assert list(opensees["link_radius"].values) == [0.02]
    assert set(opensees["verdict"].values) == {"pass"}
    mesh = read_dataset(results / "mesh_convergence.nc")
    assert list(mesh["elements_per_link"].values) == [1, 2, 4, 8]
    steps = read_dataset(results / "time_step_convergence.nc")
    assert steps.sizes["time_step"] == 4
    for ds in (mesh, steps):
        assert set(ds["check_verdict"].values) <= {"pass", "info"}
    balances = read_dataset(results / "balances.nc")
    assert sorted(balances["case"].values) == sorted(study.cases)
    # read from the chunks' summaries: the same as from the case files
    cases = list(balances["case"].values)
    xr.testing.assert_identical(balances, read_dataset(write_dataset(balance_summary(
        [workdir / "results" / "cases" / f"{c}.nc" for c in cases], cases).assign_attrs(
            balances.attrs), workdir / "balances_from_case_files.nc")))
    assert set(balances["energy_verdict"].values) == set(balances["equation_verdict"].values) \
        == {"pass"}
    html = (workdir / "results" / "report" / "report.html").read_text()
    chapter = html[html.index('id="validation"'):html.index('id="provenance"')]
    for part in ("validation-opensees", "validation-transient", "validation-convergence",
                 "validation-balances"):
        assert f'id="{part}"' in chapter
    assert "✔ pass" in chapter and "✘ fail" not in chapter
    assert chapter.count("<tr><td") >= (opensees.sizes["comparison"] // 2
                                        + len(study.cases))
    # the balances table's cases (those nearest their tolerances), their names breakable
    # after their separators only
    shown = re.findall(r'<tr><td class="case">(.*?)</td>', chapter)
    assert len(shown) == min(len(study.cases), TABLE_CASES)
    for cell in shown:
        assert cell == str(breakable(cell.replace("<wbr>", "")))
        assert cell.replace("<wbr>", "") in study.cases


def pdf_pages(pdf: bytes) -> int:
    """The number of page objects of a PDF, also inside compressed object streams."""
    texts = [pdf]
    for stream in re.findall(rb"stream\r?\n(.*?)endstream", pdf, flags=re.DOTALL):
        try:
            texts.append(zlib.decompress(stream))
        except zlib.error:
            pass
    return sum(len(re.findall(rb"/Type\s*/Page(?![s\w])", t)) for t in texts)


def test_second_call_has_nothing_to_do(tiny):
    _, first, again, _ = tiny
    assert "Finished" in first.stdout + first.stderr
    assert "Nothing to be done" in again.stdout + again.stderr


def test_a_case_outside_the_workspace_stops_the_workflow_before_any_job(tmp_path):
    config = {"base_case": str(ROOT / "config" / "reference.yaml"),
              "overrides": yaml.safe_load(TINY.read_text())["overrides"],
              # limbs reach 0.95 m and more along the path: outside the stroke, refused
              "sweeps": {"stroke": {"parameters": {"mechanism.max_length": [1.451, 0.95]}}}}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    proc = snakemake(tmp_path, path, "results/sweeps/stroke.nc", check=False)
    assert proc.returncode != 0
    errors = [line for line in (proc.stdout + proc.stderr).splitlines()
              if line.startswith("elastokin: error:")]
    assert len(errors) == 1, proc.stderr[-2000:]
    assert errors[0].startswith("elastokin: error: sweeps.stroke: case "
                                "'mechanism_max_length-0.95': limb ")
    assert "outside the stroke" in errors[0]
    assert not (tmp_path / "results").exists()          # nothing ran
    # (a case that fails inside its job loses no other case: tests/test_chunks.py)


def test_a_study_without_the_fixed_chapters_runs_none_of_their_jobs(tmp_path):
    # report.chapters: [] leaves out the validation chapter, the mode shapes and the model
    # variants: none of their jobs run, and the report says what it leaves out
    tiny = yaml.safe_load(TINY.read_text())
    config = {"base_case": str(ROOT / "config" / "reference.yaml"),
              "overrides": tiny["overrides"],
              "sweeps": {"platform_mass": tiny["sweeps"]["platform_mass"]},
              "report": {"chapters": []}}
    path = tmp_path / "sweep_only.yaml"
    path.write_text(yaml.safe_dump(config))
    proc = snakemake(tmp_path, path)
    log = proc.stdout + proc.stderr
    for rule in ("validation_opensees", "validation_mesh", "modes_base", "model_variants"):
        assert f"rule {rule}:" not in log and f"localrule {rule}:" not in log, rule
    results = tmp_path / "results"
    assert not (results / "validation").exists() and not (results / "modes").exists()
    assert not (results / "tables" / "model_variants.csv").exists()
    html = (results / "report" / "report.html").read_text()
    assert (results / "report" / "report.pdf").is_file()
    assert 'href="#validation"' not in html
    assert "leaves out the validation chapter" in html
    assert "does not check its results" in html
    # a chapter's target can still be asked for by name
    snakemake(tmp_path, path, "results/tables/model_variants.csv")
    assert (results / "tables" / "model_variants.csv").is_file()
