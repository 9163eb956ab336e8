"""The whole study from the Python API, without Snakemake: cases, sweeps, tables, claims,
figures and the report, in the workflow's layout of ``results/``.

>>> out = run_study("config/config.yaml", "results", n_jobs=2)      # doctest: +SKIP
>>> [r.verdict for r in out["claims"]]                              # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd
from joblib import Parallel, delayed

from .io.netcdf import write_dataset
from .io.tables import write_table
from .solve.run import run_case
from .study.claims import evaluate_claims, write_claims
from .study.indicators import indicator_table
from .study.spec import BASE, build_study, load_study, study_meta
from .study.sweeps import combine_sweep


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
    todo = [n for n in study.cases if overwrite or not paths[n].exists()]
    Parallel(n_jobs=n_jobs)(delayed(run_case)(study.case_settings(n), paths[n]) for n in todo)

    sweep_paths, tables = {}, []
    for name, sweep in study.sweeps.items():
        ds = combine_sweep([paths[c] for c in sweep.cases], sweep)
        sweep_paths[name] = write_dataset(ds, results / "sweeps" / f"{name}.nc")
        table = indicator_table(ds, name)
        write_table(table, results / "tables" / "indicators" / f"{name}.csv")
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table_path = write_table(table, results / "tables" / "indicators.csv")
    claims = evaluate_claims(table, study.sweep_parameters(), study.claim_options)
    claims_path = write_claims(claims, results / "tables" / "claims.json",
                               results / "tables" / "claims.csv")
    out = {"study": study, "claims": claims, "cases": paths, "sweeps": sweep_paths,
           "indicators": table_path, "claims_table": claims_path}
    if figures or report:
        from .present import figures as plotting

        figure_paths = {}
        for name, fig in study.figures.items():
            png, svg = (results / "figures" / f"{name}.{ext}" for ext in ("png", "svg"))
            plotting.draw_figure(fig, sweep_paths[fig.sweep],
                                 results / "tables" / "indicators" / f"{fig.sweep}.csv", png, svg)
            figure_paths[name] = png
        out["figures"] = figure_paths
    if report:
        from .present.report import document as report_module

        out["report"] = report_module.write_report(
            study_meta(study), paths[BASE], table_path, claims, out["figures"],
            results / "report" / "report.html", results / "report" / "report.pdf")
    return out
