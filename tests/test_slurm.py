"""End to end on a real SLURM cluster: the tiny study (config/tiny.yaml) run on a single-node
cluster of this machine through profiles/slurm (tests/slurm_cluster.py; it starts with the
session, in the background, see conftest.py), and the same study run locally; the two runs must
give the same cases, chunk summaries, sweeps, validation datasets and tables, and every rule of
the local run must have run in a SLURM job.

Skipped where SLURM, munge, the executor plugin or root are missing (slurm_cluster.SKIP says
which).
"""

import re

import pandas as pd
import pytest
import xarray as xr
from slurm_cluster import PARTITION, SKIP, ClusterError, which

from elastokin.io.netcdf import read_dataset
from elastokin.io.summaries import read_summaries

pytestmark = pytest.mark.skipif(SKIP is not None, reason=str(SKIP))


@pytest.fixture(scope="module")
def runs(slurm_study, tiny_local):
    """(cluster, the cluster run's directory, the local run's directory, the local run's
    process, the cluster run's log)."""
    if isinstance(slurm_study, Exception):
        pytest.fail(f"the test cluster did not start: {slurm_study}")
    try:
        log = slurm_study.wait()
    except ClusterError as exc:
        pytest.fail(str(exc))
    print(f"the tiny study on SLURM: {slurm_study.seconds:.0f} s from the session's start")
    local, local_run = tiny_local   # the session's local run of the same study (conftest.py)
    return slurm_study.cluster, slurm_study.workdir, local, local_run, log


def test_every_job_ran_as_a_slurm_job(runs):
    cluster, on_cluster, _, local_run, log = runs
    # a job of its own is logged as "rule NAME:", a group's job as "Group job GROUP (...):"
    # followed by its rules, indented
    alone = re.findall(r"^rule (\S+):$", log, flags=re.MULTILINE)
    grouped = re.findall(r"^\s+rule (\S+):$", log, flags=re.MULTILINE)
    groups = re.findall(r"Group job (\S+) \(jobs in", log)
    local_rules = re.findall(r"^localrule (\S+):$", log, flags=re.MULTILINE)
    ids = re.findall(r"has been submitted with SLURM jobid (\d+)", log)
    assert alone and groups == ["aggregation"]
    assert len(ids) == len(alone) + len(groups) == len(set(ids))
    assert local_rules == ["all"]  # only the target, which runs nothing
    # the rules the local run ran, every one in a SLURM job
    ran_locally = re.findall(r"^(?:local)?rule (\S+):$", local_run.stdout + local_run.stderr,
                             flags=re.MULTILINE)
    assert sorted(alone + grouped) == sorted(r for r in ran_locally if r != "all")
    for job_id in ids:
        info = cluster.run(which("scontrol"), "show", "job", "-o", job_id).stdout
        assert "JobState=COMPLETED" in info, info
        assert f"Partition={PARTITION}" in info and f"NodeList={cluster.node}" in info, info
        assert f"WorkDir={on_cluster}" in info, info


def result_files(results):
    return {p.relative_to(results) for p in results.rglob("*")
            if p.is_file() and p.relative_to(results).parts[0] not in ("logs", ".cache")}


def test_cluster_and_local_runs_give_the_same_datasets_and_tables(runs):
    _, on_cluster, local, _, _ = runs
    a, b = on_cluster / "results", local / "results"
    files = result_files(a)
    assert files == result_files(b)  # the figures and the report too
    compared = 0
    for rel in sorted(files):
        if rel.parts[0] not in ("cases", "chunks", "sweeps", "tables", "validation"):
            continue  # figures and report: images and the time of the run, not compared
        if rel.parts[0] == "chunks":             # a summary: its cases' datasets
            x, y = read_summaries([a / rel]), read_summaries([b / rel])
            assert list(x) == list(y), rel
            for name in x:
                for ds in (x[name], y[name]):
                    ds.attrs.pop("created", None)
                    ds.attrs.pop("history", None)
                xr.testing.assert_identical(x[name], y[name])
        elif rel.suffix == ".nc":
            x, y = read_dataset(a / rel), read_dataset(b / rel)
            for ds in (x, y):      # when each run made the file, not what it holds
                ds.attrs.pop("created", None)
                ds.attrs.pop("history", None)
            try:
                xr.testing.assert_identical(x, y)
            except AssertionError as exc:
                raise AssertionError(f"{rel}: {exc}") from None
        elif rel.suffix == ".csv" and "seconds" in pd.read_csv(a / rel).columns:
            # a table that states how long its runs took: equal but for those times
            pd.testing.assert_frame_equal(pd.read_csv(a / rel).drop(columns="seconds"),
                                          pd.read_csv(b / rel).drop(columns="seconds"))
        elif rel.suffix in (".csv", ".json"):
            assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
        else:
            continue
        compared += 1
    kinds = {rel.parts[0] for rel in files if rel.suffix in (".nc", ".csv", ".json")}
    assert kinds == {"cases", "chunks", "sweeps", "tables", "validation", "sensitivity",
                     "workspace", "modes"} and compared >= 15
