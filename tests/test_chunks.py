"""Many cases per process: the chunks of a study, the case cache, cases that store their
indicators only, and the chunks' summaries.

Truths: the chunks partition the cases (each once, at most ``chunk_size`` a chunk, sizes equal
to within one), a changed value changes one chunk; a case that keeps its indicators only gives
the same indicator table as its full dataset; a failing case of a chunk loses no other case; a
chunk's summary holds each case's indicators as its case file gives them, so a sweep and the
balances read from summaries equal those read from the case files.
"""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from test_workflow import ROOT, TINY

from elastokin.errors import ConfigError, WorkspaceError
from elastokin.io.netcdf import read_dataset
from elastokin.io.summaries import read_summaries
from elastokin.pipeline import run_chunk
from elastokin.study.indicators import indicator_table
from elastokin.study.spec import BASE, build_study
from elastokin.study.sweeps import combine_sweep
from elastokin.validation.convergence import balance_summary

OVERRIDES = yaml.safe_load(TINY.read_text())["overrides"]


def _study(masses, radii=(0.02,), **execution):
    return build_study({
        "base_case": str(ROOT / "config" / "reference.yaml"), "overrides": OVERRIDES,
        "execution": execution,
        "sweeps": {"grid": {"product": {"platform.mass": list(masses),
                                        "section.radius": list(radii)}}}})


def test_chunks_partition_the_cases_in_balanced_chunks():
    study = _study([26.28, 31.28, 36.28, 41.28, 46.28], [0.016, 0.02, 0.024], chunk_size=4)
    chunks = study.chunks
    cases = [c for chunk in chunks.values() for c in chunk]
    assert sorted(cases) == sorted(study.cases) and len(cases) == len(set(cases))
    sizes = [len(c) for c in chunks.values()]
    assert max(sizes) <= 4 and max(sizes) - min(sizes) <= 1 and len(chunks) == 4   # 15 cases
    assert study.chunk_of(BASE) in chunks


def test_a_changed_value_changes_one_chunk():
    before = _study([26.28, 31.28, 36.28, 41.28], chunk_size=2).chunks
    after = _study([26.28, 31.28, 36.28, 42.0], chunk_size=2).chunks
    changed = [k for k in before if before[k] != after[k]]
    assert changed == ["cases.1"]


@pytest.mark.parametrize("n_cases, size, n_chunks", [
    (9, 64, 1), (10, 64, 2), (17, 64, 2), (64, 64, 2), (65, 64, 2), (101, 64, 2), (276, 64, 6), (1000, 64, 16),
    (1025, 65, 16), (10000, 200, 50)])
def test_auto_chunk_size_grows_as_the_root_of_the_study(n_cases, size, n_chunks):
    # max(64, ceil(2 sqrt(n))) in an even number of chunks, two from ten cases: a chunk's
    # start costs about five cases; the numbers of the chunk_size documentation
    from elastokin.study.execution import auto_chunk_size, chunks_of

    assert auto_chunk_size(n_cases) == size
    chunks = chunks_of({}, [f"c{k}" for k in range(n_cases)], "auto")
    assert len(chunks) == n_chunks and max(map(len, chunks.values())) <= size


@pytest.mark.parametrize("execution, message", [
    ({"chunk_size": 0}, "execution.chunk_size: expected 'auto' or an integer >= 1, got 0"),
    ({"chunk_size": 2.0}, "execution.chunk_size: expected 'auto' or an integer >= 1, got 2.0"),
    ({"chunk_size": "big"},
     "execution.chunk_size: expected 'auto' or an integer >= 1, got 'big'"),
    ({"store": "some"}, "execution.store: expected one of 'full', 'indicators', got 'some'"),
    ({"chunks": 3}, "execution: unknown key 'chunks'"),
    ({"sweep_histories_max_cases": -1},
     "execution.sweep_histories_max_cases: expected a number >= 0, got -1"),
])
def test_bad_execution_settings_are_refused(execution, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        _study([26.28], **execution)


@pytest.fixture(scope="module")
def chunk(tmp_path_factory):
    """Three cases of the tiny study computed as one chunk, full and indicators only."""
    study = _study([26.28, 36.28, 46.28], store="indicators")
    names = list(study.cases)
    root = tmp_path_factory.mktemp("chunk")
    settings = [study.case_settings(n) for n in names]
    full = run_chunk(settings, [root / "full" / f"{n}.nc" for n in names], log=lambda _: None,
                     summary=root / "full.nc")
    small = run_chunk(settings, [root / "small" / f"{n}.nc" for n in names],
                      [study.stores_indicators_only(n) for n in names], log=lambda _: None,
                      summary=root / "small.nc")
    return study, names, full, small


def test_indicators_only_give_the_same_table_as_the_full_histories(chunk):
    study, names, full, small = chunk
    assert not study.stores_indicators_only(BASE)       # the base case keeps its histories
    sweep = study.sweep("grid")
    order = [names.index(c) for c in sweep.cases]
    tables = [indicator_table(combine_sweep([paths[i] for i in order], sweep), "grid")
              for paths in (full, small)]
    a, b = (t.sort_values(["case", "quantity", "statistic", "limb"]).reset_index(drop=True)
            for t in tables)
    pd.testing.assert_frame_equal(a.drop(columns="value"), b.drop(columns="value"))
    np.testing.assert_allclose(b["value"], a["value"], rtol=1e-12, atol=0)
    reduced = read_dataset(small[names.index("platform_mass-26.28")])
    assert reduced.attrs["store"] == "indicators" and "time" not in reduced.dims
    for name, da in reduced.data_vars.items():
        assert da.attrs.get("units") and da.attrs.get("long_name"), name


def test_a_sweep_beyond_its_histories_limit_keeps_the_same_indicators(chunk):
    # the same truth as above: a sweep of more than execution.sweep_histories_max_cases cases
    # reduces its full case datasets to their indicators before combining them
    study, names, full, _ = chunk
    sweep = study.sweep("grid")
    paths = [full[names.index(c)] for c in sweep.cases]
    kept = combine_sweep(paths, sweep, histories_max_cases=len(paths))
    reduced = combine_sweep(paths, sweep, histories_max_cases=len(paths) - 1)
    assert "time" in kept.dims and "time" not in reduced.dims
    assert "natural_frequency" in reduced and "modal_time" in reduced.dims
    a, b = (indicator_table(ds, "grid").sort_values(["case", "quantity", "statistic", "limb"])
            .reset_index(drop=True) for ds in (kept, reduced))
    pd.testing.assert_frame_equal(a.drop(columns="value"), b.drop(columns="value"))
    np.testing.assert_allclose(b["value"], a["value"], rtol=1e-12, atol=0)
    assert study.execution["sweep_histories_max_cases"] == 25        # the schema's default


def test_balances_read_the_same_from_indicators_only(chunk):
    # every case dataset keeps β (config/reference.yaml: average acceleration); one written
    # without it gives β from its configuration
    _, names, full, small = chunk
    xr.testing.assert_allclose(balance_summary(full, names), balance_summary(small, names),
                               rtol=1e-12)
    assert {read_dataset(p).attrs.get("newmark_beta") for p in [*full, *small]} == {0.25}
    without = [read_dataset(p) for p in full]
    for ds in without:
        del ds.attrs["newmark_beta"]
    _assert_identical_but_when(balance_summary(without, names), balance_summary(full, names))


def test_the_cache_keeps_finished_cases_when_one_case_fails(tmp_path):
    study = _study([26.28, 36.28])
    settings = [study.case_settings(n) for n in study.cases]
    bad = {**settings[0], "name": "refused", "mechanism": {**settings[0]["mechanism"],
                                                          "max_length": 0.95}}
    outputs = [tmp_path / "cases" / f"{s['name']}.nc" for s in (settings[0], bad, settings[1])]
    lines = []
    with pytest.raises(WorkspaceError, match="^refused: "):     # the failed case's name first
        run_chunk([settings[0], bad, settings[1]], outputs, cache=tmp_path / "cache",
                  log=lines.append)
    assert outputs[0].is_file() and outputs[2].is_file() and not outputs[1].exists()
    assert any(line.startswith("elastokin: error: refused:") for line in lines)
    # the workflow removes a failed job's outputs; the rerun takes both from the cache
    computed = [outputs[0].read_bytes(), outputs[2].read_bytes()]
    for path in outputs:
        path.unlink(missing_ok=True)
    lines.clear()
    run_chunk([settings[0], settings[1]], [outputs[0], outputs[2]], cache=tmp_path / "cache",
              log=lines.append)
    assert all("from the cache" in line for line in lines) and len(lines) == 2
    assert [outputs[0].read_bytes(), outputs[2].read_bytes()] == computed


def test_compiling_the_kernels_first_skips_what_a_base_case_cannot_shorten():
    # the workflow's onstart loads the kernels from the study's base case cut to two steps; a
    # quintic move longer than two steps cannot be cut, and is reported, not raised
    from elastokin.model.settings import apply_overrides, read_settings
    from elastokin.solve.run import compile_kernels

    settings = read_settings(ROOT / "config" / "reference.yaml")
    seconds, notes = compile_kernels(settings)
    assert seconds >= 0 and notes == []
    quintic = apply_overrides(settings, [
        "trajectory.kind=quintic", "trajectory.quintic.move_duration=0.5",
        "trajectory.quintic.start_position=[0.95, -0.15, 0.0]",
        "trajectory.quintic.end_position=[0.9, -0.15, 0.0]",
        "trajectory.quintic.start_orientation=[0.0, 0.0, 1.5707963267948966]",
        "trajectory.quintic.end_orientation=[0.0, 0.0, 1.5707963267948966]"])
    _, notes = compile_kernels(quintic)
    assert len(notes) == 2 and all("move_duration" in n for n in notes)


def test_the_warm_kernels_marker_follows_the_solver_the_base_case_and_the_cache(
        tmp_path, monkeypatch):
    # the onstart's load of the kernels is skipped where this marker exists: it must change
    # with the solver's code and the base case, live with numba's cache, and a new solver's
    # marker replaces the old one's
    from elastokin import provenance

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    solver, settings = "ab" * 32, {"section": {"radius": 0.02}}
    marker = provenance.kernels_warm_marker(solver, settings)
    assert marker.parent == tmp_path / "numba" and not marker.exists()
    assert provenance.kernels_warm_marker(solver, {"section": {"radius": 0.03}}) != marker
    assert provenance.kernels_warm_marker(solver, settings) == marker
    other_case = provenance.kernels_warm_marker(solver, {"section": {"radius": 0.03}})
    new_solver = provenance.kernels_warm_marker("cd" * 32, settings)
    assert new_solver != marker
    provenance.mark_kernels_warm(marker)
    provenance.mark_kernels_warm(other_case)
    assert marker.exists() and other_case.exists()     # two base cases of one solver
    provenance.mark_kernels_warm(new_solver)
    assert new_solver.exists() and not marker.exists() and not other_case.exists()
    # a cache folder that cannot be written keeps no marker: the kernels load every time
    monkeypatch.setattr(provenance.os, "access", lambda *args: False)
    assert provenance.kernels_warm_marker(solver, settings) is None


def test_a_sweep_of_indicators_reads_only_what_its_indicators_need(chunk):
    # the indicators of a case from the variables indicator_sources names equal those of the
    # whole dataset (case_indicators of the full file: the definition)
    from elastokin.study.indicators import case_indicators, indicator_sources

    path = chunk[2][0]
    full = read_dataset(path)
    part = read_dataset(path, indicator_sources)
    assert "equivalent_stress" not in part and set(part.attrs) == set(full.attrs)
    a, b = case_indicators(full), case_indicators(part)
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert set(a.attrs) == set(b.attrs)
    for key in set(a.attrs) - {"history", "created"}:
        np.testing.assert_array_equal(a.attrs[key], b.attrs[key], err_msg=key)


def _without_history(ds):
    return ds.assign_attrs(history="", created="")


def _assert_identical_but_when(a, b):
    """Two datasets made alike, maybe a second apart: identical but for their creation stamp,
    which their histories also begin with."""
    assert a.attrs["history"].replace(a.attrs["created"], b.attrs["created"]) \
        == b.attrs["history"]
    xr.testing.assert_identical(_without_history(a), _without_history(b))


def test_a_chunks_summary_holds_each_cases_indicators(chunk):
    # the indicators-only case files are the summary's datasets, exactly; a full case file
    # gives them by case_indicators (the definition), up to the time it was reduced
    from elastokin.study.indicators import case_indicators

    study, names, full, small = chunk
    for kind, paths in (("small", small), ("full", full)):
        summary = read_summaries([paths[0].parents[1] / f"{kind}.nc"])
        assert list(summary) == names
        for name, path in zip(names, paths):
            ds = read_dataset(path)
            if kind == "small" and study.stores_indicators_only(name):
                xr.testing.assert_identical(summary[name], ds)
            else:
                xr.testing.assert_identical(_without_history(summary[name]),
                                            _without_history(case_indicators(ds)))


def test_a_sweep_and_the_balances_from_summaries_equal_those_from_case_files(chunk):
    study, names, full, small = chunk
    sweep = study.sweep("grid")
    for kind, paths in (("full", full), ("small", small)):
        summary = read_summaries([paths[0].parents[1] / f"{kind}.nc"])
        files = dict(zip(names, paths))
        # a sweep of indicators (here: more cases than its histories limit)
        a, b = (combine_sweep([source[c] for c in sweep.cases], sweep, histories_max_cases=1)
                for source in (files, summary))
        xr.testing.assert_identical(_without_history(a), _without_history(b))
        pd.testing.assert_frame_equal(indicator_table(a, "grid"), indicator_table(b, "grid"))
        _assert_identical_but_when(balance_summary(paths, names),
                                   balance_summary([summary[n] for n in names], names))


def test_a_chunk_taken_from_the_cache_writes_the_same_summary(tmp_path):
    study = _study([26.28, 36.28])
    settings = [study.case_settings(n) for n in study.cases]
    outputs = [tmp_path / "cases" / f"{n}.nc" for n in study.cases]
    run_chunk(settings, outputs, cache=tmp_path / "cache", log=lambda _: None,
              summary=tmp_path / "first.nc")
    for path in outputs:
        path.unlink()
    lines = []
    run_chunk(settings, outputs, cache=tmp_path / "cache", log=lines.append,
              summary=tmp_path / "again.nc")
    assert all("from the cache" in line for line in lines)
    first, again = (read_summaries([tmp_path / f]) for f in ("first.nc", "again.nc"))
    assert list(first) == list(again) == list(study.cases)
    for name in first:
        xr.testing.assert_identical(_without_history(first[name]), _without_history(again[name]))


def test_a_job_stops_on_bad_input_with_one_line_and_status_1(tmp_path, capfd):
    # a workflow job (elastokin.io.log.logged): the error's one line in the job's log and on
    # its stderr, exit status 1, and no traceback of the job's script; any other error keeps
    # its traceback
    from elastokin.errors import ConfigError
    from elastokin.io.log import logged

    log = tmp_path / "logs" / "job.log"
    with pytest.raises(SystemExit) as info, logged(log):
        print("working")
        raise ConfigError("section.radius: expected a number > 0, got -1")
    line = "elastokin: error: section.radius: expected a number > 0, got -1"
    assert info.value.code == 1
    assert log.read_text().splitlines() == ["working", line]
    assert capfd.readouterr().err.strip() == line
    with pytest.raises(ZeroDivisionError), logged(log):
        print(1 / 0)
    assert "Traceback" in log.read_text() and "ZeroDivisionError" in log.read_text()
