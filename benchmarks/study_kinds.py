"""What each kind of work adds to a study: one clean ``snakemake --cores 2`` run, its jobs read
from Snakemake's log, and their core-seconds summed by kind (the sweeps of the paper, the
readings, the sensitivity sample, the workspace map, the optimisation, the mode shapes, the
validation chapter, the report).

A chunk of cases is shared among the kinds of its cases in proportion to their number (a chunk
holds cases of several kinds; a case at half the time step counts as one). Core-seconds / 2 is
what a kind adds to the wall time on two cores when the jobs keep both busy.

    python benchmarks/study_kinds.py [--config STUDY.yaml] [--json benchmarks/study_kinds.json]
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import re
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

RULE_KINDS = {
    "sensitivity": "sensitivity", "figures_sensitivity": "sensitivity",
    "workspace_map": "workspace map", "figures_workspace": "workspace map",
    "optimise": "optimisation", "optimum_case": "optimisation",
    "figures_optimisation": "optimisation",
    "modes_base": "mode shapes", "figures_mode_shapes": "mode shapes",
    "model_variants": "model variants",
    "report": "report", "claims": "claims and tables", "indicator_table": "claims and tables",
}


def parse_log(text: str) -> list[dict]:
    """The jobs of a Snakemake log: rule, wildcards, threads, start and end (datetime)."""
    jobs, stamp, current = {}, None, None
    for line in text.splitlines():
        m = re.match(r"\[(\w{3} \w{3}\s+\d+ [\d:]+ \d{4})\]", line)
        if m:
            stamp = dt.datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
            continue
        m = re.match(r"(?:local)?rule (\S+):$", line.strip())
        if m:
            current = {"rule": m.group(1), "start": stamp, "threads": 1, "wildcards": ""}
            continue
        if current is not None:
            m = re.match(r"\s+jobid: (\d+)", line)
            if m:
                jobs[m.group(1)] = current
            m = re.match(r"\s+threads: (\d+)", line)
            if m:
                current["threads"] = int(m.group(1))
            m = re.match(r"\s+wildcards: (.*)", line)
            if m:
                current["wildcards"] = m.group(1)
        m = re.match(r"Finished job(?:id)?:? (\d+)", line.strip())
        if m and m.group(1) in jobs:
            jobs[m.group(1)]["end"] = stamp
    return [j for j in jobs.values() if j.get("end") and j.get("start")]


def case_kinds(study) -> dict[str, str]:
    """The kind of work each case of a study is there for."""
    kinds = {}
    for sweep in study.sweeps.values():
        for case in sweep.cases:
            if not sweep.reading:
                kinds[case] = "paper sweeps"
            else:
                kinds.setdefault(case, "readings")
    for case in study.sensitivity_cases:
        kinds.setdefault(case, "sensitivity")
    return kinds


def job_kinds(job: dict, chunk_shares: dict[str, dict[str, float]]) -> dict[str, float]:
    """The kinds of work a job did, each with its share of the job: a chunk's cases may be of
    several kinds (shared by their number), any other job is of one."""
    rule = job["rule"]
    if rule.startswith("simulate_cases."):
        return chunk_shares.get("cases." + rule.split(".", 1)[1], {"paper sweeps": 1.0})
    if rule.startswith("validation"):
        return {"validation": 1.0}
    if rule.startswith("sweeps_"):
        return {"paper sweeps" if rule.startswith("sweeps_study.") else "readings": 1.0}
    if rule.startswith("figures"):
        return {RULE_KINDS.get(rule, "paper figures"): 1.0}
    return {RULE_KINDS.get(rule, rule): 1.0}


def study_kinds(config: str | None = None) -> dict:
    from elastokin.study.spec import load_study

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        study = load_study(ROOT / (config or "config/config.yaml"))
    kinds = case_kinds(study)
    chunk_shares = {chunk: {kind: n / len(cases) for kind, n in
                            Counter(kinds.get(c, "paper sweeps") for c in cases).items()}
                    for chunk, cases in study.chunks.items()}
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [shutil.which("snakemake") or "snakemake", "--cores", "2", "-d", tmp, "-s",
               str(ROOT / "Snakefile")]
        if config:
            cmd += ["--config", f"study={ROOT / config}"]
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
        wall = time.perf_counter() - start
        if proc.returncode != 0:
            sys.exit(f"benchmark: the study failed (exit {proc.returncode}):\n"
                     f"{proc.stderr[-3000:]}")
        log = max(Path(tmp, ".snakemake", "log").glob("*.log")).read_text()
    seconds, counts = defaultdict(float), Counter()
    for job in parse_log(log):
        core_s = (job["end"] - job["start"]).total_seconds() * job["threads"]
        for kind, share in job_kinds(job, chunk_shares).items():
            seconds[kind] += core_s * share
            counts[kind] += 1
    cases = Counter(kinds.values())
    return {"wall_s": wall, "n_cases": len(study.cases),
            "kinds": {k: {"core_s": seconds[k], "jobs": counts[k], "cases": cases.get(k, 0)}
                      for k in sorted(seconds, key=seconds.get, reverse=True)}}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None, help="study file (default config/config.yaml)")
    parser.add_argument("--json", default="benchmarks/study_kinds.json", help="output file")
    args = parser.parse_args(argv)
    out = study_kinds(args.config)
    total = sum(v["core_s"] for v in out["kinds"].values())
    print(f"study: {out['n_cases']} cases, snakemake --cores 2 from clean: {out['wall_s']:.0f} s; "
          f"{total:.0f} core-s in jobs (1 s resolution)")
    print(f"{'kind':<20} {'cases':>6} {'jobs':>5} {'core-s':>8} {'share':>6}")
    for kind, v in out["kinds"].items():
        print(f"{kind:<20} {v['cases']:>6} {v['jobs']:>5} {v['core_s']:>8.0f} "
              f"{v['core_s'] / total:>6.0%}")
    Path(args.json).write_text(json.dumps(out, indent=2))
    print(f"-> {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
