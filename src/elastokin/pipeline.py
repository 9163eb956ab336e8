"""The whole study from the Python API, without Snakemake: cases, sweeps, tables, claims,
figures and the report, in the workflow's layout of ``results/``.

>>> out = run_study("config/config.yaml", "results", n_jobs=2)      # doctest: +SKIP
>>> [r.verdict for r in out["claims"]]                              # doctest: +SKIP
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from joblib import Parallel, delayed

from .io import yamltext
from .io.log import logger, phase
from .io.netcdf import write_dataset
from .io.pools import POOL_OPTIONS, one_thread_per_worker
from .io.tables import write_table
from .model.config import build_case
from .solve.run import run
from .solve.run import summary as case_summary
from .study.claims import evaluate_readings, write_claims, write_readings
from .study.indicators import case_indicators, indicator_table
from .study.readings import AS_CONFIGURED
from .study.spec import BASE, build_study, load_study, study_meta
from .study.sweeps import combine_sweep


def case_key(settings: dict, indicators_only: bool, solver_source: str) -> str:
    """What a case's dataset is a function of: its settings, what it stores and the solver's
    source (:func:`elastokin.provenance.source_digest`), as a SHA-256 prefix."""
    text = json.dumps({"settings": settings, "indicators_only": bool(indicators_only),
                       "solver": solver_source}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _cached(cache: Path, name: str, key: str) -> Path:
    return cache / f"{name}.{key}.nc"


def _link(source: Path, target: Path) -> None:
    """``target`` becomes the same file as ``source`` (a hard link; a copy where links fail),
    atomically."""
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.link")
    tmp.unlink(missing_ok=True)
    try:
        os.link(source, tmp)
    except OSError:
        shutil.copyfile(source, tmp)
    os.replace(tmp, target)


def run_chunk(settings: list[dict], outputs: list, indicators_only: list[bool] | None = None,
              cache: str | Path | None = None, log=None,
              summary: str | Path | None = None, solver_digest: str | None = None
              ) -> list[Path]:
    """Simulate the cases of one chunk in this process, one after the other: case ``i`` from
    its settings (plain data) into ``outputs[i]``, its full dataset or, where
    ``indicators_only[i]``, its indicators only (:func:`~elastokin.study.indicators.case_indicators`).

    The imports and the compiled kernels are loaded once for the whole chunk, and each dataset
    is written atomically as soon as its case is done. With a ``cache`` folder, each finished
    dataset is also kept there under its :func:`case_key`, and a case whose key is there is
    taken from it instead of computed: when one case of a chunk fails (and the workflow removes
    the chunk's outputs), the cases already done are not lost, and a rerun computes only what
    is missing. A failing case does not stop the others; the first error is raised at the end.
    ``log`` receives one line a case (default: the package's logger, at INFO).

    With a ``summary`` path, the indicators of every case of the chunk
    (:func:`~elastokin.study.indicators.case_indicators`, whatever the case stores) are also
    written there, stacked in one file (:func:`~elastokin.io.summaries.write_summary`): the
    steps that need every case of a large study read one file a chunk, not one a case. It is
    written once every case is done.

    ``solver_digest`` is the solver's :func:`~elastokin.provenance.source_digest` for the
    cache keys, when the caller has it (the workflow does, so that the chunk's keys are the
    digest its rule was run for); else it is computed here.
    """
    import time

    from .errors import ElastokinError
    from .io.netcdf import read_dataset
    from .io.summaries import write_summary
    from .provenance import source_digest
    from .study.indicators import indicator_sources

    log = log or logger.info
    if len(outputs) != len(settings):
        raise ValueError(f"run_chunk: expected one output per case ({len(settings)}), got "
                         f"{len(outputs)}")
    indicators_only = indicators_only or [False] * len(settings)
    solver = ("" if cache is None else
              solver_digest if solver_digest is not None else source_digest("solver"))
    written, failed, said = [], [], set()
    reduced = {}                      # each case's indicators (by name), for the summary
    for case_settings, output, reduce in zip(settings, outputs, indicators_only):
        output = Path(output)
        name = case_settings.get("name", output.stem)
        key = case_key(case_settings, reduce, solver)
        if cache is not None and _cached(Path(cache), name, key).is_file():
            _link(_cached(Path(cache), name, key), output)
            written.append(output)
            log(f"{name}: from the cache ({key}) -> {output}")
            if summary is not None:
                ds = read_dataset(output, indicator_sources)
                reduced[name] = ds if ds.attrs.get("store") == "indicators" else case_indicators(ds)
            continue
        start = time.perf_counter()
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                case = build_case(case_settings)
                ds = run(case)
        except ElastokinError as exc:
            log(f"elastokin: error: {name}: {exc}")
            failed.append((name, exc))
            continue
        for message in dict.fromkeys(str(w.message) for w in caught):
            if message not in said:        # a warning that every case shares, said once
                said.add(message)
                log(f"elastokin: warning: {message}")
        line = case_summary(ds, time.perf_counter() - start)
        if reduce or summary is not None:
            reduced[name] = case_indicators(ds)
        if reduce:
            ds = reduced[name]
        written.append(write_dataset(ds, output, case.output.compression))
        if cache is not None:
            for old in Path(cache).glob(f"{name}.*.nc"):
                old.unlink(missing_ok=True)
            _link(output, _cached(Path(cache), name, key))
        log(f"{line} -> {output}{' (indicators)' if reduce else ''}")
    if failed:
        name, exc = failed[0]
        others = (f" (and {len(failed) - 1} other case{'s' * (len(failed) > 2)} of the chunk: "
                  "see its log)" if len(failed) > 1 else "")
        raise type(exc)(f"{name}: {exc}{others}") from exc
    if summary is not None:
        write_summary(reduced, summary, f"elastokin summary of {len(reduced)} cases")
    return written


def indicator_outputs(datasets, outputs) -> np.ndarray:
    """The outputs (n_cases, len(outputs)) of case datasets (paths or datasets, in order) from
    their indicators, by name (:data:`elastokin.study.sensitivity.OUTPUTS`)."""
    import xarray as xr

    from .io.netcdf import read_dataset
    from .study.sensitivity import outputs_of

    tables = []
    for k, item in enumerate(datasets):
        ds = read_dataset(item) if not isinstance(item, xr.Dataset) else item
        tables.append(indicator_table(ds, "outputs").assign(case=str(k)))
    return outputs_of(pd.concat(tables, ignore_index=True), [str(k) for k in range(len(tables))],
                      outputs)


def sensitivity_outputs(datasets, spec) -> np.ndarray:
    """The outputs (n_cases, n_outputs) of a sensitivity sample's case datasets (paths or
    datasets, in the sample's order), from their indicators (:func:`indicator_outputs`)."""
    return indicator_outputs(datasets, spec.outputs)


def design_outputs(settings: list[dict]) -> np.ndarray:
    """The outputs (n, len(EVALUATED)) of designs given as case settings: each case simulated
    in this process and reduced to its indicators
    (:data:`elastokin.study.optimisation.EVALUATED`)."""
    from .study.optimisation import EVALUATED

    datasets = []
    for case_settings in settings:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # said by the study's checks, not per design
            datasets.append(case_indicators(run(build_case(case_settings))))
    return indicator_outputs(datasets, EVALUATED)


def run_optimisation(spec, base_settings: dict, n_jobs: int = 1, log=None):
    """The optimisation of :mod:`elastokin.study.optimisation` with the solver as its model:
    each generation's new designs simulated ``n_jobs`` at a time (joblib processes)."""
    from .study.optimisation import design_settings, optimise

    def evaluate(designs: list[dict]) -> np.ndarray:
        settings = [design_settings(spec, base_settings, d, f"design-{k}")
                    for k, d in enumerate(designs)]
        parts = [settings[k::n_jobs] for k in range(n_jobs) if settings[k::n_jobs]]
        with one_thread_per_worker():
            results = Parallel(n_jobs=len(parts), **POOL_OPTIONS)(
                delayed(design_outputs)(p) for p in parts)
        out = np.empty((len(settings), results[0].shape[1]))
        for k, values in enumerate(results):
            out[k::n_jobs] = values
        return out

    return optimise(spec, base_settings, evaluate, log=log)


def write_chosen(ds, path) -> str:
    """Write the chosen design of an optimisation dataset (:func:`run_optimisation`) as YAML:
    ``design`` ({dotted key: value}, null when no design is feasible) and its outputs; return a
    line about it."""
    from .io.atomic import atomic_write
    from .study.optimisation import chosen_design

    design = chosen_design(ds)
    k = int(ds.attrs["chosen_design"])
    outputs = ({} if design is None else
               {name: float(ds[name].values[k]) for name in (
                   "link_mass", "peak_displacement_error", "peak_stress",
                   "lowest_first_frequency")})
    text = yamltext.dump({"design": design, "outputs": outputs}, sort_keys=False)
    atomic_write(Path(path), lambda tmp: Path(tmp).write_text(text))
    if design is None:
        return f"no feasible design among {ds.sizes['design']} -> {path}"
    return (f"chosen design {design}: {outputs['link_mass']:.3f} kg, peak error "
            f"{outputs['peak_displacement_error'] * 1e6:.2f} um -> {path}")


def run_chosen(spec, base_settings: dict, chosen, output) -> Path:
    """The chosen design of an optimisation (its YAML, :func:`write_chosen`) as a full case
    named ``optimum``, written to ``output``.

    Raises
    ------
    ElastokinError
        When no design was feasible (nothing to compute).
    """
    from .errors import ElastokinError
    from .model.settings import read_settings
    from .study.optimisation import design_settings

    design = (read_settings(chosen) or {}).get("design")
    if not design:
        raise ElastokinError(f"{chosen}: no design of the optimisation satisfies its "
                             "constraints; relax optimisation.constraints or widen the ranges")
    return run_chunk([design_settings(spec, base_settings, design, "optimum")], [output])[0]


def run_study(config: str | Path | dict, results: str | Path = "results", n_jobs: int = 1, *,
              config_dir: str | Path | None = None, figures: bool = True, report: bool = True,
              overwrite: bool = False) -> dict[str, Any]:
    """Run a study without Snakemake: every case (in parallel with joblib), every sweep, the
    indicator table, the claims and, optionally, the figures and the report.

    Parameters
    ----------
    config
        A study configuration file, or its contents (then ``config_dir`` resolves its paths).
    results
        The results directory (the workflow's layout: ``cases/``, ``sweeps/``, ``tables/``,
        ``figures/``, ``report/``).
    n_jobs
        Cases simulated at once (joblib processes).
    overwrite
        Recompute cases whose dataset already exists.

    Returns
    -------
    dict
        ``study``, ``claims`` (list of :class:`ClaimResult`) and the paths written.
    """
    if isinstance(config, dict):
        study = build_study(config, config_dir or ".")
    else:
        study = load_study(config)
    results = Path(results)
    paths = {name: results / "cases" / f"{name}.nc" for name in study.cases}
    todo = {chunk: [n for n in cases if overwrite or not paths[n].exists()]
            for chunk, cases in study.chunks.items()}
    chunks = [cases for cases in todo.values() if cases]
    logger.info("study: %d cases to compute in %d chunks (%d already there)",
                sum(map(len, chunks)), len(chunks), len(paths) - sum(map(len, chunks)))
    done = Parallel(n_jobs=n_jobs, return_as="generator", **POOL_OPTIONS)(
        delayed(run_chunk)([study.case_settings(n) for n in cases], [paths[n] for n in cases],
                           [study.stores_indicators_only(n) for n in cases])
        for cases in chunks)
    with phase("study: cases"), one_thread_per_worker():
        for k, written in enumerate(done):
            logger.info("study: chunk %d of %d done (%d cases)", k + 1, len(chunks),
                        len(written))

    logger.info("study: %d sweeps, indicators and claims", len(study.sweeps))
    sweep_paths, tables = {}, []
    for name, sweep in study.sweeps.items():
        ds = combine_sweep([paths[c] for c in sweep.cases], sweep)
        sweep_paths[name] = write_dataset(ds, results / "sweeps" / f"{name}.nc")
        table = indicator_table(ds, name)
        write_table(table, results / "tables" / "indicators" / f"{name}.csv")
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table_path = write_table(table, results / "tables" / "indicators.csv")
    by_reading = evaluate_readings(table, study.readings, study.sweep_parameters(),
                                   study.claim_options)
    claims = by_reading[AS_CONFIGURED]
    claims_path = write_claims(claims, results / "tables" / "claims.json",
                               results / "tables" / "claims.csv")
    write_readings(by_reading, results / "tables" / "claims_by_reading.json",
                   results / "tables" / "claims_by_reading.csv")
    out = {"study": study, "claims": claims, "cases": paths, "sweeps": sweep_paths,
           "indicators": table_path, "claims_table": claims_path}
    if study.sensitivity is not None:
        from .study.sensitivity import analyze, sample

        logger.info("study: Sobol indices")
        spec = study.sensitivity
        ds = analyze(spec, sample(spec),
                     sensitivity_outputs([paths[n] for n in study.sensitivity_cases], spec))
        out["sensitivity"] = write_dataset(ds, results / "sensitivity" / "sobol.nc")
    if study.workspace is not None:
        from .solve.workspace import workspace_map_parallel

        logger.info("study: workspace map")
        grid = study.workspace
        ds = workspace_map_parallel(build_case(study.base_settings), grid["x"], grid["y"],
                                    orientation=grid.get("orientation"),
                                    n_modes=grid["n_modes"], n_jobs=n_jobs)
        out["workspace"] = write_dataset(ds, results / "workspace" / "map.nc")
    if figures or report:
        from .present import figures as plotting

        logger.info("study: figures")
        figure_paths = {}
        for name, fig in study.figures.items():
            png, svg = (results / "figures" / f"{name}.{ext}" for ext in ("png", "svg"))
            plotting.draw_figure(fig, sweep_paths[fig.sweep],
                                 results / "tables" / "indicators" / f"{fig.sweep}.csv", png, svg)
            figure_paths[name] = png
        out["figures"] = figure_paths
    if report:
        from .present.report import document as report_module

        logger.info("study: report")
        out["report"] = report_module.write_report(
            study_meta(study), paths[BASE], table_path, claims, out["figures"],
            results / "report" / "report.html", results / "report" / "report.pdf",
            readings=results / "tables" / "claims_by_reading.json")
    return out
