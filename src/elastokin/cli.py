"""Command line: ``elastokin run`` and ``elastokin modes``.

Errors that bad input causes are printed as one line, ``elastokin: error: …``, with exit status 2;
nothing is written at the output path. On a terminal each phase of the work is reported on
stderr as it ends (the package's INFO log, :mod:`elastokin.io.log`), with a progress bar for the
time steps; elsewhere (a pipe, a log file) only warnings and errors, unless ``-v``; ``-q``
keeps only errors and warnings and drops the result line.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import time as clock
import warnings

import numpy as np

from ._version import __version__
from .errors import ElastokinError


class _Progress:
    """A one-line progress bar on a terminal; silent otherwise."""

    def __init__(self, total: int, stream=sys.stderr, enabled: bool = True):
        self.total, self.stream = total, stream
        self.enabled = enabled and stream.isatty()
        self.start, self.last = clock.perf_counter(), -1.0

    def __call__(self, k: int) -> None:
        now = clock.perf_counter()
        if not self.enabled or (now - self.last < 0.1 and k < self.total):
            return
        self.last = now
        done = int(30 * k / self.total)
        self.stream.write(f"\r[{'#' * done}{'.' * (30 - done)}] step {k}/{self.total} "
                          f"{now - self.start:5.1f} s")
        if k == self.total:
            self.stream.write("\n")
        self.stream.flush()


EXAMPLES = {
    "run": """examples:
  elastokin run config/reference.yaml -o case.nc
  elastokin run config/reference.yaml --set section.radius=0.016 --set platform.mass=46.28 -o thin.nc
  elastokin run config/reference.yaml --set integration.initial_state=rest -q -o rest.nc""",
    "modes": """examples:
  elastokin modes config/reference.yaml
  elastokin modes config/reference.yaml --time 0 0.5 1.0 -n 6
  elastokin modes config/reference.yaml -o modes.nc --vtk modes.vtu""",
}


def _parser() -> argparse.ArgumentParser:
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="elastokin", description=__doc__.splitlines()[0], formatter_class=raw,
        epilog=EXAMPLES["run"] + "\n" + EXAMPLES["modes"].split("\n", 1)[1]
        + "\n\nthe parametric study: snakemake --cores 2 (see README.md)")
    parser.add_argument("--version", action="version", version=f"elastokin {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="override a configuration value, e.g. section.radius=0.002")
    verbosity = common.add_mutually_exclusive_group()
    verbosity.add_argument("-q", "--quiet", action="store_true",
                           help="errors and warnings only, no progress and no result line")
    verbosity.add_argument("-v", "--verbose", action="store_true",
                           help="every phase as it starts and ends, also when not on a terminal")

    run = sub.add_parser("run", parents=[common], help="simulate one case to a netCDF file",
                         epilog=EXAMPLES["run"], formatter_class=raw)
    run.add_argument("config", help="case configuration (YAML)")
    run.add_argument("-o", "--output", required=True, help="netCDF file to write")
    run.add_argument("--threads", type=_positive_int, default=None, metavar="N",
                     help="threads for the case: 1 integrates and reduces (energy balance, "
                          "stresses) in turn; 2 or more reduce on a second thread while the "
                          "integration goes on, with identical results (default: 2 where the "
                          "process may use two cores or more, else 1)")

    modes = sub.add_parser("modes", parents=[common], epilog=EXAMPLES["modes"],
                           formatter_class=raw,
                           help="print the lowest natural frequencies (and write the mode "
                                "shapes)")
    modes.add_argument("config", help="case configuration (YAML)")
    modes.add_argument("--time", type=float, nargs="+", default=[0.0], metavar="T",
                       help="instants along the trajectory, s (default 0)")
    modes.add_argument("-n", "--n-modes", type=int, default=None,
                       help="number of modes (default: modal.n_modes of the configuration)")
    modes.add_argument("-o", "--output", default=None,
                       help="netCDF file of the frequencies, normalised mode shapes, modal "
                            "masses, kinetic-energy shares and the robot's geometry")
    modes.add_argument("--vtk", default=None, metavar="FILE",
                       help="VTK file (.vtu or .vtk) of the robot's mesh and its mode shapes "
                            "for ParaView (one --time instant)")
    return parser


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, got {text!r}")
    return value


def _available_cores() -> int:
    """The cores this process may run on (its affinity where the system has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:               # not on Linux
        return os.cpu_count() or 1


def _warn(caught) -> None:
    for w in caught:
        print(f"elastokin: warning: {w.message}", file=sys.stderr)


def _run(args) -> None:
    from .io.atomic import check_output_path
    from .io.log import phase
    from .io.netcdf import write_dataset
    from .model.config import load_case
    from .solve.case import simulate
    from .solve.dataset import to_dataset

    # the output path first: a run is never lost to an unwritable path after the work
    check_output_path(args.output, protect=[args.config])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        case = load_case(args.config, args.overrides)
        n_steps = case.integration.n_steps(case.trajectory.duration)
        start = clock.perf_counter()
        progress = _Progress(n_steps, enabled=logging.getLogger("elastokin").isEnabledFor(
            logging.INFO))
        threads = args.threads if args.threads is not None else min(2, _available_cores())
        result = simulate(case, progress=progress, threads=threads)
    _warn(caught)
    with phase(f"{case.name}: writing {args.output}"):
        path = write_dataset(to_dataset(case, result), args.output, case.output.compression)
    if args.quiet:
        return
    peak = result.equivalent_stress.max()
    print(f"{case.name}: {n_steps} steps, {result.n_dof} DOF, "
          f"{clock.perf_counter() - start:.2f} s; max |displacement error| "
          f"{np.abs(result.displacement_error[:, :3]).max() * 1e6:.3f} um, max equivalent stress "
          f"{peak / 1e6:.3f} MPa, f1(t=0) {result.natural_frequency[0, 0]:.2f} Hz -> {path}")


def _modes(args) -> None:
    from .io.atomic import check_output_path
    from .io.log import phase
    from .io.netcdf import write_dataset
    from .model.config import load_case
    from .solve.case import frequencies_at
    from .solve.shapes import instantaneous_structures, modal_analysis, to_modes_dataset

    # the output paths first: the modes are never lost to an unwritable path after the work
    if args.output is not None:
        check_output_path(args.output, protect=[args.config])
    if args.vtk is not None:
        from .present.vtk import check_vtk_path

        check_output_path(args.vtk, protect=[args.config], option="--vtk")
        check_vtk_path(args.vtk)
        if len(args.time) != 1:
            raise ElastokinError(f"--vtk: expected one --time instant (a VTK file holds one "
                                 f"pose), got {len(args.time)}")
    if args.n_modes is not None and args.n_modes < 1:
        raise ElastokinError(f"--n-modes: expected a number of modes >= 1, got {args.n_modes}")
    # the warnings of the work are told once it has succeeded; an error is told alone
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        case = load_case(args.config, args.overrides)
        n_modes = args.n_modes or case.modal.n_modes
        times = np.asarray(args.time, float)
        bad = times[~np.isfinite(times) | (times < 0) | (times > case.trajectory.duration)]
        if bad.size:
            raise ElastokinError(f"--time: expected instants in [0, "
                                 f"{case.trajectory.duration:g}] s, got {bad[0]:g}")
        structures = instantaneous_structures(case, times)
        assembler = structures[2]
        if not 1 <= n_modes <= assembler.n_dof:
            raise ElastokinError(f"--n-modes: expected 1…{assembler.n_dof}, got {n_modes}")
        written = []
        if args.output is None and args.vtk is None:
            with phase(f"{case.name}: {n_modes} modes at {len(times)} instants"):
                freq = frequencies_at(assembler, range(len(times)), n_modes, times)
        else:
            with phase(f"{case.name}: {n_modes} modes and their shapes at {len(times)} instants"):
                ds = to_modes_dataset(case, modal_analysis(case, times, n_modes, structures))
            freq = ds["natural_frequency"].values
    _warn(caught)
    if args.output is not None:
        with phase(f"{case.name}: writing {args.output}"):
            written.append(write_dataset(ds, args.output))
    if args.vtk is not None:
        from .present.vtk import write_vtk

        with phase(f"{case.name}: writing {args.vtk}"):
            written.append(write_vtk(ds, args.vtk))
    if args.quiet:
        return
    print(f"natural frequencies of {case.name!r}, Hz ({assembler.n_dof} DOF)")
    print("mode " + "".join(f"{f't = {t:g} s':>14}" for t in times))
    for i in range(n_modes):
        print(f"{i + 1:4d} " + "".join(f"{f:14.3f}" for f in freq[:, i]))
    for path in written:
        print(f"-> {path}")


def _log_level(args, stream=sys.stderr) -> int:
    """What the command shows of the package's log: warnings when quiet or not on a terminal,
    the phases (INFO) on a terminal, their starts too (DEBUG) when verbose."""
    if args.quiet:
        return logging.WARNING
    if args.verbose:
        return logging.DEBUG
    return logging.INFO if stream.isatty() else logging.WARNING


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    logger = logging.getLogger("elastokin")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("elastokin: %(message)s"))
    previous = logger.level
    logger.addHandler(handler)
    logger.setLevel(_log_level(args))
    try:
        {"run": _run, "modes": _modes}[args.command](args)
    except ElastokinError as exc:
        print(f"elastokin: error: {exc}", file=sys.stderr)
        return 2
    finally:
        logger.removeHandler(handler)
        logger.setLevel(previous)
    return 0


if __name__ == "__main__":
    sys.exit(main())
