"""What each of the report's fixed chapters adds to a study: the product sweep of the scaling
benchmark (about 100 cases, full histories) from a clean results/ with every fixed chapter,
with each one left out in turn (``report.chapters``), and with none.

The variants run interleaved, ``--repeat`` rounds of all of them, so that a drift of the host
during the benchmark touches every variant alike; the median of each is reported.

    python benchmarks/chapter_costs.py [--cases 100] [--repeat 2] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

from elastokin.study.spec import FIXED_CHAPTERS, load_study

# the scaling benchmark's study and its way of timing snakemake, from the script beside this one
sys.path.insert(0, str(Path(__file__).resolve().parent))
from run import _snakemake, machine, scaling_config


def variants() -> dict[str, list[str]]:
    """The ``report.chapters`` of each variant, by its label."""
    out = {"all": list(FIXED_CHAPTERS)}
    out |= {f"without {c}": [k for k in FIXED_CHAPTERS if k != c] for c in FIXED_CHAPTERS}
    out["none"] = []
    return out


def chapter_costs(n_cases: int = 100, repeat: int = 2) -> dict:
    """Wall times (s) of ``snakemake --cores 2`` from clean for each variant, ``repeat`` rounds
    of all variants in turn."""
    chosen = variants()
    runs: dict[str, list[float]] = {label: [] for label in chosen}
    with tempfile.TemporaryDirectory() as tmp:
        studies = {}
        for k, (label, chapters) in enumerate(chosen.items()):
            studies[label] = Path(tmp) / f"study{k}.yaml"
            studies[label].write_text(yaml.safe_dump(
                scaling_config(n_cases, "full", chapters)))
        cases = len(load_study(studies["all"]).cases)
        for _ in range(repeat):
            for label, study in studies.items():
                workdir = Path(tmp) / "run"
                wall, _ = _snakemake(workdir, study, "--cores", "2")
                shutil.rmtree(workdir, ignore_errors=True)
                runs[label].append(wall)
    return {"machine": machine(), "cases": cases, "chapters": chosen,
            "runs_s": runs, "median_s": {k: float(np.median(v)) for k, v in runs.items()}}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100, help="cases of the sweep (about)")
    parser.add_argument("--repeat", type=int, default=2, help="rounds of all variants")
    parser.add_argument("--json", help="write the results to this file")
    args = parser.parse_args(argv)
    if args.cases < 1 or args.repeat < 1:
        parser.error(f"--cases and --repeat: expected at least 1, got {args.cases} and "
                     f"{args.repeat}")
    out = chapter_costs(args.cases, args.repeat)
    print(f"{out['cases']} cases, snakemake --cores 2 from clean, {args.repeat} rounds in turn")
    for label, walls in out["runs_s"].items():
        runs = ", ".join(f"{t:.1f}" for t in walls)
        print(f"  {label:<26} {out['median_s'][label]:6.1f} s  (runs: {runs})")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))
        print(f"-> {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
