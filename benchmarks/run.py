"""Benchmark of elastokin: the solver, the modal analysis, their scaling, and the study.

Run from the repository root::

    python benchmarks/run.py                      # solver and modal benchmarks
    python benchmarks/run.py --study              # also the tiny and the full default study
                                                  # (3 clean runs each, --study-repeat N)
    python benchmarks/run.py --json bench.json    # where the table goes as JSON
    python benchmarks/run.py --scale              # also the scaling studies: 10, 100, 1000
                                                  # cases from clean, `snakemake -n` up to 10,000
    python benchmarks/run.py --scale-only --scale-sizes 10,100 --scale-repeat 3
                                                  # only those, the median of 3 clean runs each
    python benchmarks/run.py --paper-only         # only the default study's own sweeps (the
                                                  # paper's 17 cases), with and without the
                                                  # report's fixed chapters, 3 clean runs each

Every figure is the median of several repetitions, on one core (BLAS threads pinned to 1).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy

import elastokin
import elastokin.study.spec
from elastokin.solve import case as solver
from elastokin.solve.compiled import integrate_trajectory
from elastokin.solve.modal import natural_frequencies
from elastokin.solve.newmark import MatrixStep, Rayleigh, integrate

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "config" / "reference.yaml"


def machine() -> dict:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__,
            "elastokin": elastokin.__version__, "blas_threads": os.environ["OMP_NUM_THREADS"]}


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def prepared(overrides=(), n_steps=1000):
    """The assembler and loads of the reference case along its first ``n_steps`` steps."""
    case = elastokin.load_case(REFERENCE, list(overrides))
    dt = case.integration.time_step
    t = dt * np.arange(n_steps + 1)
    poses = solver.nominal_motion(case, t)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    return case, asm, asm.loads()


def _newmark_loop(overrides=(), n_steps=1000, compiled=True):
    """A call that integrates ``n_steps`` Newmark steps of the reference case, matrices and
    loads re-evaluated at every step: the compiled whole-trajectory loop that ``simulate``
    runs, or (``compiled=False``) the step-by-step path it replaced."""
    case, asm, loads = prepared(overrides, n_steps)
    damping = Rayleigh(17.2, 1.75e-5)
    u0 = np.zeros(asm.n_dof)
    dt = case.integration.time_step
    if compiled:
        return lambda: integrate_trajectory(asm, loads, dt, u0, u0, u0, damping=damping)
    return lambda: integrate(lambda k: asm.step(k, damping, loads[k]), n_steps, dt, u0, u0)


def newmark_rate(overrides=(), n_steps=1000, repeat=5, compiled=True) -> float:
    """Newmark steps per second of :func:`_newmark_loop`."""
    return n_steps / median_time(_newmark_loop(overrides, n_steps, compiled), repeat)


def modal_time(overrides=(), n_modes=10, repeat=20) -> float:
    """Seconds for the lowest ``n_modes`` natural frequencies at one pose: assembling the
    banded M_q, K_q and solving (dense below ``modal.DENSE_LIMIT`` DOF, sparse above), as
    ``simulate`` does (:func:`elastokin.solve.case.frequencies_at`)."""
    _, asm, _ = prepared(overrides, 2)
    t = np.zeros(1)
    return median_time(lambda: solver.frequencies_at(asm, [0], n_modes, t), repeat)


def dense_modal_time(overrides=(), n_modes=10, repeat=20) -> float:
    """The same on the plain dense path (the assembled dense matrices, LAPACK ``eigh``)."""
    _, asm, _ = prepared(overrides, 2)

    def once():
        M, K = asm.matrices(0)
        natural_frequencies(K.to_dense(), M.to_dense(), n_modes)
    return median_time(once, repeat)


_FIRST_RUN = """
import time
start = time.perf_counter()
import numpy as np
from elastokin.solve import case as solver
import elastokin
case = elastokin.load_case({config!r}, ["trajectory.duration=0.002", "modal.n_instants=2"])
poses = solver.nominal_motion(case, case.integration.time_step * np.arange(11))
asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
solver.frequencies_at(asm, [0], 10, np.zeros(1))
u0 = np.zeros(asm.n_dof)
from elastokin.solve.newmark import integrate
integrate(lambda k: asm.step(k), 10, case.integration.time_step, u0, u0)
print(time.perf_counter() - start)
"""


def first_run_times() -> dict:
    """Wall time of a fresh process that imports elastokin and runs one modal analysis and 10
    Newmark steps of the reference case: with an empty numba cache (the kernels compile), then
    with the cache that the first run filled (what every later process pays: importing numba
    and loading the compiled kernels)."""
    code = _FIRST_RUN.format(config=str(REFERENCE))
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for key in ("first_run_empty_numba_cache_s", "first_run_filled_numba_cache_s"):
            proc = subprocess.run([sys.executable, "-c", code], env=env, check=False,
                                  capture_output=True, text=True, cwd=ROOT)
            if proc.returncode:
                raise RuntimeError(f"first run failed:\n{proc.stderr}")
            out[key] = float(proc.stdout.split()[-1])
    return out


def fast_equals_dense(n_steps=200) -> float:
    """Largest relative difference of the fast (structured) and the dense reference path."""
    case, asm, loads = prepared((), n_steps)
    damping = Rayleigh(17.2, 1.75e-5)
    dt = case.integration.time_step
    u0 = np.zeros(asm.n_dof)
    fast = integrate(lambda k: asm.step(k, damping, loads[k]), n_steps, dt, u0, u0)

    def dense(k):
        M, K = asm.matrices(k)
        return MatrixStep(M.to_dense(), damping, K.to_dense(), loads[k])
    ref = integrate(dense, n_steps, dt, u0, u0)
    return float(np.abs(fast.displacement - ref.displacement).max()
                 / np.abs(ref.displacement).max())


def scaling(kind: str, counts=(4, 8, 16, 32, 64, 128)) -> dict:
    step, modal = [], []
    for n in counts:
        o = [f"discretization.element={kind}", f"discretization.elements_per_link={n}"]
        steps = max(20, 2000 // n)
        step.append(1.0 / newmark_rate(o, n_steps=steps, repeat=3))
        modal.append(modal_time(o, repeat=3 if n > 32 else 10))
    counts = np.asarray(counts)
    fit = counts >= 8
    return {
        "elements_per_link": counts.tolist(), "seconds_per_step": step, "seconds_per_modal": modal,
        "step_exponent": float(np.polyfit(np.log(counts[fit]), np.log(np.array(step)[fit]), 1)[0]),
        "modal_exponent": float(np.polyfit(np.log(counts[fit]), np.log(np.array(modal)[fit]),
                                           1)[0]),
    }


def study_time(study: str | dict | None, repeat: int = 1) -> dict:
    """Wall time of ``snakemake --cores 2`` from a clean results directory (a new scratch
    directory each run, the numba cache already filled): the median and every run, s.
    ``study``: a study file relative to the repository, a study configuration (a mapping), or
    None for the default study."""
    runs = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [shutil.which("snakemake") or "snakemake", "--cores", "2", "-d", tmp, "-s",
                   str(ROOT / "Snakefile"), "--quiet"]
            if isinstance(study, dict):
                path = Path(tmp) / "study.yaml"
                path.write_text(json.dumps(study))      # JSON is YAML
                cmd += ["--config", f"study={path}"]
            elif study:
                cmd += ["--config", f"study={ROOT / study}"]
            start = time.perf_counter()
            proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
            runs.append(time.perf_counter() - start)
            if proc.returncode != 0:
                name = (study if isinstance(study, str) else
                        "config/config.yaml" if study is None else "given as a mapping")
                sys.exit(f"benchmark: the study {name} failed (exit {proc.returncode}):\n"
                         f"{proc.stderr[-3000:]}")
    return {"median_s": float(np.median(runs)), "runs_s": runs}


LATER_CHAPTERS = ("sensitivity", "workspace_map", "optimisation", "readings")
"""The parts of the default study beyond the paper's own sweeps."""


def paper_study(chapters: list[str] | None = None) -> dict:
    """The default study with its own sweeps only (the paper's 17 cases and 12 figures), none
    of :data:`LATER_CHAPTERS`, and the report's fixed chapters ``chapters``
    (``report.chapters``; None: the default, all of them)."""
    import yaml

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for key in LATER_CHAPTERS:
        config.pop(key, None)
    config["base_case"] = str(ROOT / "config" / config["base_case"])
    if chapters is not None:
        config.setdefault("report", {})["chapters"] = list(chapters)
    return config


def process_rate(repeat: int = 5) -> dict:
    """Whole-process cost of a case from the command line (`elastokin run`, new process): the
    reference case over 1 s (5,000 steps) and 6 s (30,000 steps) of its circle; the marginal
    rate is the extra steps over the extra time. Run with the command's default threads (a
    second thread reduces the blocks of steps where the process has two cores) and with
    ``--threads 1``, interleaved; each also as CPU time (user + system of the process), the
    cost a case has where every core runs a case of its own.

    Between the repetitions the compiled Newmark loop alone is timed too (1,000 steps of the
    reference case, in this process): the marginal rate with two threads cannot exceed it (the
    steps are sequential), so the pair, measured together, tells a slow host from slow code."""
    out = {}
    threads = {"": [], "_one_thread": ["--threads", "1"]}
    runs = {(label, duration): [] for label in threads for duration in (1, 6)}
    cpu = {key: [] for key in runs}
    kernel = _newmark_loop()
    kernel()                                 # compiled and cached before the first timing
    kernel_runs = []
    for _ in range(repeat):
        kernel_runs.append(median_time(kernel, 3))
        for label, extra in threads.items():
            for duration in (1, 6):
                with tempfile.TemporaryDirectory() as tmp:
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    start = time.perf_counter()
                    subprocess.run([sys.executable, "-m", "elastokin.cli", "run",
                                    str(REFERENCE), "-o", str(Path(tmp) / "case.nc"), "-q",
                                    "--set", f"trajectory.duration={duration}", *extra],
                                   check=True, capture_output=True)
                    runs[label, duration].append(time.perf_counter() - start)
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    cpu[label, duration].append(after.ru_utime - before.ru_utime
                                                + after.ru_stime - before.ru_stime)
    for label in threads:
        for duration in (1, 6):
            out[f"process_{duration}s_path{label}_s"] = float(np.median(runs[label, duration]))
            out[f"process_{duration}s_path{label}_cpu_s"] = float(np.median(cpu[label,
                                                                                duration]))
        for kind in ("", "_cpu"):
            out[f"process_marginal{label}{kind}_steps_per_s"] = 25000 / (
                out[f"process_6s_path{label}{kind}_s"] - out[f"process_1s_path{label}{kind}_s"])
    out["newmark_loop_alongside_steps_per_s"] = 1000 / float(np.median(kernel_runs))
    return out


def chunk_fixed_cost(n_cases: int = 6) -> float:
    """The fixed cost of a case inside a chunk: the time a case of 10 steps takes in a process
    that has already computed one (imports and compiled kernels loaded), s, median."""
    from elastokin.pipeline import run_chunk
    from elastokin.study.spec import build_study

    study = build_study({"base_case": str(REFERENCE),
                         "overrides": {"trajectory.duration": 10 * 2e-4, "modal.n_instants": 2},
                         "sweeps": {"m": {"parameters": {"platform.mass": [
                             30.0 + k for k in range(n_cases)]}}}})
    names = list(study.cases)
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        settings = [study.case_settings(n) for n in names]
        run_chunk(settings[:1], [Path(tmp) / "warm.nc"], log=lambda _: None)
        for k, name in enumerate(names):
            start = time.perf_counter()
            run_chunk([settings[k]], [Path(tmp) / f"{name}.nc"], log=lambda _: None)
            times.append(time.perf_counter() - start)
    return float(np.median(times))


def workspace_map_time(n_side: int = 100, n_jobs: int = 2) -> dict:
    """Wall time of a workspace map of n_side × n_side poses around the reference path on
    ``n_jobs`` processes (joblib over the rows of the grid), s."""
    from elastokin.solve.workspace import workspace_map_parallel

    case = elastokin.load_case(REFERENCE)
    x = np.linspace(0.80, 1.10, n_side)
    y = np.linspace(-0.30, 0.00, n_side)
    workspace_map_parallel(case, x[:4], y[:4], n_jobs=1)          # warm the kernels
    start = time.perf_counter()
    ds = workspace_map_parallel(case, x, y, n_jobs=n_jobs)
    wall = time.perf_counter() - start
    return {"poses": n_side * n_side, "analysed": int((ds.mask == 0).sum()), "wall_s": wall,
            "n_jobs": n_jobs}


def scaling_config(n_cases: int, store: str, chapters: list[str] | None = None) -> dict:
    """A product sweep of about ``n_cases`` cases (platform masses × link radii) on the
    reference case, without figures; the report's chapters that need no case as
    ``chapters`` (``report.chapters``; None: the default, all of them)."""
    n_mass = round(float(np.sqrt(n_cases)))
    n_radius = round(n_cases / n_mass)
    masses = np.round(np.linspace(26.0, 46.0, n_mass), 6).tolist()
    radii = np.round(np.linspace(0.015, 0.025, n_radius), 7).tolist()
    config = {"base_case": str(REFERENCE), "execution": {"store": store},
              "sweeps": {"grid": {"product": {
                  "platform.mass": {"values": masses, "units": "kg",
                                    "long_name": "platform mass"},
                  "section.radius": {"values": radii, "units": "m",
                                     "long_name": "link radius"}}}}}
    if chapters is not None:
        config["report"] = {"chapters": list(chapters)}
    return config


def _snakemake(workdir: Path, study: Path, *extra: str) -> tuple[float, int]:
    """Wall time (s) of one snakemake call in a new process, and the largest resident set of
    any process it started (kB)."""
    code = ("import resource, subprocess, sys, time; t = time.perf_counter(); "
            "p = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
            "print(time.perf_counter() - t, "
            "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, p.returncode); "
            "sys.stderr.write(p.stderr[-3000:] if p.returncode else '')")
    cmd = [sys.executable, "-c", code, shutil.which("snakemake") or "snakemake", "-s",
           str(ROOT / "Snakefile"), "-d", str(workdir), "--config", f"study={study}",
           "--quiet", *extra]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    wall, rss, code = proc.stdout.split()
    if int(code) != 0:
        sys.exit(f"benchmark: snakemake {' '.join(extra)} on {study} failed:\n{proc.stderr}")
    return float(wall), int(rss)


def scaling_studies(sizes=(10, 100, 1000), dry_sizes=(10, 100, 1000, 10000),
                    repeat: int = 1, bare_below: int = 1000) -> dict:
    """Studies of 10, 100 and 1,000 cases (a product sweep; the 1,000 store indicators only),
    each ``repeat`` times from a clean results/: median wall time, time per case, largest
    process memory; those of fewer than ``bare_below`` cases also without the report's
    chapters that need no case (``report.chapters: []``, "bare"); and the time of
    `snakemake -n` up to 10,000 cases."""
    import yaml

    out = {"runs": [], "dry_runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        for n in dry_sizes:
            study = Path(tmp) / f"dry{n}.yaml"
            study.write_text(yaml.safe_dump(scaling_config(n, "indicators")))
            wall, _ = _snakemake(Path(tmp) / f"dry{n}", study, "-n")
            n_cases = len(elastokin.study.spec.load_study(study).cases)
            out["dry_runs"].append({"cases": n_cases, "snakemake_n_s": wall})
        variants = [(n, "all") for n in sizes] + [(n, "bare") for n in sizes if n < bare_below]
        for n, chapters in variants:
            store = "indicators" if n >= 1000 else "full"
            study = Path(tmp) / f"study{n}-{chapters}.yaml"
            study.write_text(yaml.safe_dump(scaling_config(
                n, store, None if chapters == "all" else [])))
            n_cases = len(elastokin.study.spec.load_study(study).cases)
            walls, peak = [], 0
            for _ in range(repeat):
                wall, rss = _snakemake(Path(tmp) / f"run{n}", study, "--cores", "2")
                walls.append(wall)
                peak = max(peak, rss)
                shutil.rmtree(Path(tmp) / f"run{n}", ignore_errors=True)
            wall = float(np.median(walls))
            out["runs"].append({"cases": n_cases, "store": store, "chapters": chapters,
                                "wall_s": wall, "runs_s": walls, "s_per_case": wall / n_cases,
                                "max_rss_mb": peak / 1024})
    return out


def scaling_figure(scale: dict, path: Path) -> Path:
    """Time per case against the number of cases (log axes), as the benchmark measured it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.6), layout="constrained")
    labels = {"all": "whole study, snakemake --cores 2, clean (median; bars: min to max)",
              "bare": "the same without the chapters that need no case (report.chapters: [])"}
    for chapters, fmt in (("all", "o-"), ("bare", "s--")):
        runs = [r for r in scale["runs"] if r.get("chapters", "all") == chapters]
        if not runs:
            continue
        cases = np.array([r["cases"] for r in runs])
        per_case = np.array([r["s_per_case"] for r in runs])
        # the spread of the repeated runs (min to max) about the median
        spread = np.array([[r["wall_s"] - min(r["runs_s"]), max(r["runs_s"]) - r["wall_s"]]
                           for r in runs]).T / cases
        ax.errorbar(cases, per_case, yerr=spread, fmt=fmt, capsize=3, label=labels[chapters])
        for r in runs:
            ax.annotate(f"{r['wall_s']:.0f} s, {r['max_rss_mb']:.0f} MB",
                        (r["cases"], r["s_per_case"]), textcoords="offset points",
                        xytext=(5, 5 if chapters == "all" else -12), fontsize="small")
    ax.margins(x=0.15, y=0.2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("number of cases (1)")
    ax.set_ylabel("wall time per case (s)")
    ax.set_title("Scaling of a study (reference case, 5,000 steps a case)")
    fig.legend(loc="outside lower center", fontsize="small")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default="benchmarks/results.json", help="output file")
    parser.add_argument("--study", action="store_true", help="also time the studies")
    parser.add_argument("--no-scaling", action="store_true", help="skip the mesh scaling")
    parser.add_argument("--study-repeat", type=int, default=3, metavar="N",
                        help="runs of each study (the median is reported; default 3)")
    parser.add_argument("--scale", action="store_true",
                        help="also the scaling studies (10, 100, 1,000 cases; ~10 min)")
    parser.add_argument("--scale-only", action="store_true",
                        help="only the process, chunk and scaling figures")
    parser.add_argument("--paper-only", action="store_true",
                        help="only the default study's own sweeps (the paper's 17 cases), "
                             "with the report's fixed chapters and without, from clean "
                             "(--study-repeat runs each)")
    parser.add_argument("--scale-sizes", default="10,100,1000", metavar="N,N,...",
                        help="cases of the scaling studies (default 10,100,1000)")
    parser.add_argument("--scale-repeat", type=int, default=1, metavar="N",
                        help="clean runs of each scaling study (the median is reported; "
                             "default 1: the 1,000 cases take 5-12 min a run)")
    args = parser.parse_args(argv)
    try:
        sizes = tuple(int(n) for n in args.scale_sizes.split(","))
    except ValueError:
        parser.error(f"--scale-sizes: expected numbers of cases like 10,100,1000, got "
                     f"{args.scale_sizes!r}")
    if args.scale_repeat < 1:
        parser.error(f"--scale-repeat: expected at least 1 run, got {args.scale_repeat}")
    scale = {"sizes": sizes, "repeat": args.scale_repeat}
    # made first: the figures go next to the table, and a missing folder must not cost a run
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    if args.scale_only:
        out = {"machine": machine(), **process_rate()}
        out["chunk_fixed_cost_s"] = chunk_fixed_cost()
        out["workspace_map"] = workspace_map_time()
        out["scale"] = scaling_studies(**scale)
        scaling_figure(out["scale"], Path(args.json).with_name("scaling.png"))
        _print_scale(out)
        Path(args.json).write_text(json.dumps(out, indent=2))
        print(f"-> {args.json}, {Path(args.json).with_name('scaling.png')}")
        return 0

    if args.paper_only:
        out = {"machine": machine()}
        for key, chapters in (("paper_study", None), ("paper_study_no_fixed_chapters", [])):
            out[key] = study_time(paper_study(chapters), args.study_repeat)
            runs = ", ".join(f"{t:.1f}" for t in out[key]["runs_s"])
            print(f"{key.replace('_', ' ')}, snakemake --cores 2, clean: median "
                  f"{out[key]['median_s']:.1f} s (runs: {runs})")
        Path(args.json).write_text(json.dumps(out, indent=2))
        print(f"-> {args.json}")
        return 0

    out = {"machine": machine()}
    out["newmark_steps_per_s_hermite5"] = newmark_rate()
    out["newmark_steps_per_s_hermite3"] = newmark_rate(["discretization.element=hermite3"])
    out["newmark_steps_per_s_hermite5_step_by_step"] = newmark_rate(compiled=False)
    out["modal_10_modes_s"] = modal_time()
    out["modal_10_modes_dense_path_s"] = dense_modal_time()
    out["fast_vs_dense_max_relative_difference"] = fast_equals_dense()
    if not args.no_scaling:
        out["scaling_hermite5"] = scaling("hermite5")
        out["scaling_hermite3"] = scaling("hermite3")
    try:
        from elastokin.validation.opensees_bench import benchmark_against_opensees
    except ImportError as exc:
        out["opensees"] = f"not run: {exc}"
    else:
        out["opensees"] = benchmark_against_opensees()
    out.update(first_run_times())
    out.update(process_rate())
    out["chunk_fixed_cost_s"] = chunk_fixed_cost()
    if args.scale:
        out["workspace_map"] = workspace_map_time()
        out["scale"] = scaling_studies(**scale)
        scaling_figure(out["scale"], Path(args.json).with_name("scaling.png"))
    if args.study:
        out["tiny_study"] = study_time("config/tiny.yaml", args.study_repeat)
        out["full_study"] = study_time(None, args.study_repeat)

    m = out["machine"]
    print(f"machine: {m['cpu']}, {m['cores']} cores, Python {m['python']}, numpy {m['numpy']},"
          f" scipy {m['scipy']}, BLAS threads {m['blas_threads']}")
    rows = [("Newmark steps/s, hermite5, default mesh", out["newmark_steps_per_s_hermite5"], ">= 10000"),
            ("Newmark steps/s, hermite3, default mesh", out["newmark_steps_per_s_hermite3"], ""),
            ("  hermite5, the step-by-step path (Python per step)",
             out["newmark_steps_per_s_hermite5_step_by_step"], ""),
            ("lowest 10 modes at one pose, ms", 1e3 * out["modal_10_modes_s"], "<= 5"),
            ("  the same on the plain dense path, ms",
             1e3 * out["modal_10_modes_dense_path_s"], ""),
            ("fast vs dense path, max rel. difference", out["fast_vs_dense_max_relative_difference"], "round-off")]
    for kind in ("hermite5", "hermite3"):
        sc = out.get(f"scaling_{kind}")
        if sc:
            rows.append((f"step cost exponent vs elements/link, {kind}", sc["step_exponent"], "<= 1.2"))
            rows.append((f"modal cost exponent vs elements/link, {kind}", sc["modal_exponent"], "<= 1.2"))
    if isinstance(out["opensees"], dict):
        for key, value in out["opensees"].items():
            rows.append((f"OpenSees: {key}", value, ""))
    rows.append(("first run in a fresh process, empty numba cache, s",
                 out["first_run_empty_numba_cache_s"], ""))
    rows.append(("first run in a fresh process, numba cache filled, s",
                 out["first_run_filled_numba_cache_s"], ""))
    for key in ("tiny_study", "full_study"):
        if key in out:
            runs = ", ".join(f"{t:.1f}" for t in out[key]["runs_s"])
            rows.append((f"{key.replace('_', ' ')}, snakemake --cores 2, clean, median s",
                         out[key]["median_s"],
                         ("<= 30" if key == "full_study" else "") + f"  (runs: {runs})"))
    rows.append(("whole process, reference case over 1 s of its path, s",
                 out["process_1s_path_s"], ""))
    rows.append(("whole process, marginal steps/s (1 s vs 6 s path)",
                 out["process_marginal_steps_per_s"], ">= 30000"))
    rows.append(("  the same, --threads 1", out["process_marginal_one_thread_steps_per_s"], ""))
    rows.append(("  the same in CPU time, --threads 1",
                 out["process_marginal_one_thread_cpu_steps_per_s"], ""))
    rows.append(("  the compiled Newmark loop alone, timed between them, steps/s",
                 out["newmark_loop_alongside_steps_per_s"], ""))
    rows.append(("fixed cost of a case inside a chunk, s", out["chunk_fixed_cost_s"], "<= 0.15"))
    width = max(len(r[0]) for r in rows)
    for name, value, target in rows:
        print(f"{name:<{width}}  {value:>12.4g}  {target}")
    if "scale" in out:
        _print_scale(out)
    Path(args.json).write_text(json.dumps(out, indent=2))
    print(f"-> {args.json}")
    return 0


def _print_scale(out: dict) -> None:
    if "workspace_map" in out:
        w = out["workspace_map"]
        print(f"workspace map: {w['poses']} poses ({w['analysed']} analysed) in "
              f"{w['wall_s']:.1f} s on {w['n_jobs']} processes (target <= 60 s)")
    if "process_marginal_steps_per_s" in out:
        for label, name in (("", "default threads"), ("_one_thread", "--threads 1")):
            print(f"whole process, {name}: {out[f'process_1s_path{label}_s']:.2f} s (1 s "
                  f"path), {out[f'process_6s_path{label}_s']:.2f} s (6 s path): marginal "
                  f"{out[f'process_marginal{label}_steps_per_s']:.0f} steps/s (CPU time "
                  f"{out[f'process_1s_path{label}_cpu_s']:.2f} / "
                  f"{out[f'process_6s_path{label}_cpu_s']:.2f} s: "
                  f"{out[f'process_marginal{label}_cpu_steps_per_s']:.0f} steps/s)")
        print(f"the compiled Newmark loop alone, timed between those runs (the bound of the "
              f"marginal rate): {out['newmark_loop_alongside_steps_per_s']:.0f} steps/s")
        print(f"fixed cost of a case in a chunk {out['chunk_fixed_cost_s']:.3f} s")
    for r in out["scale"]["runs"]:
        runs = ", ".join(f"{t:.1f}" for t in r["runs_s"])
        bare = ", no fixed chapters" if r.get("chapters") == "bare" else ""
        print(f"{r['cases']:6d} cases ({r['store']}{bare}): {r['wall_s']:7.1f} s (median of "
              f"{len(r['runs_s'])}: {runs}), {r['s_per_case']:.3f} s a case, largest process "
              f"{r['max_rss_mb']:.0f} MB")
    for r in out["scale"]["dry_runs"]:
        print(f"{r['cases']:6d} cases: snakemake -n {r['snakemake_n_s']:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
