"""Command line: ``elastokin run`` and ``elastokin modes``.

Errors that bad input causes are printed as one line, ``elastokin: error: …``, with exit status 2;
nothing is written at the output path.
"""

from __future__ import annotations

import argparse
import sys
import time as clock
import warnings

import numpy as np

from ._version import __version__
from .errors import ElastokinError


class _Progress:
    """A one-line progress bar on a terminal; silent otherwise."""

    def __init__(self, total: int, stream=sys.stderr):
        self.total, self.stream = total, stream
        self.enabled = stream.isatty()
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


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="elastokin", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"elastokin {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    overrides = argparse.ArgumentParser(add_help=False)
    overrides.add_argument("--set", dest="overrides", action="append", default=[],
                           metavar="KEY=VALUE",
                           help="override a configuration value, e.g. section.radius=0.002")

    run = sub.add_parser("run", parents=[overrides], help="simulate one case to a netCDF file")
    run.add_argument("config", help="case configuration (YAML)")
    run.add_argument("-o", "--output", required=True, help="netCDF file to write")

    modes = sub.add_parser("modes", parents=[overrides],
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


def _warn(caught) -> None:
    for w in caught:
        print(f"elastokin: warning: {w.message}", file=sys.stderr)


def _run(args) -> None:
    from .io.atomic import check_output_path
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
        result = simulate(case, progress=_Progress(n_steps))
    _warn(caught)
    path = write_dataset(to_dataset(case, result), args.output)
    peak = result.equivalent_stress.max()
    print(f"{case.name}: {n_steps} steps, {result.n_dof} DOF, "
          f"{clock.perf_counter() - start:.2f} s; max |displacement error| "
          f"{np.abs(result.displacement_error[:, :3]).max() * 1e6:.3f} um, max equivalent stress "
          f"{peak / 1e6:.3f} MPa, f1(t=0) {result.natural_frequency[0, 0]:.2f} Hz -> {path}")


def _modes(args) -> None:
    from .io.atomic import check_output_path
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
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        case = load_case(args.config, args.overrides)
    _warn(caught)
    n_modes = args.n_modes or case.modal.n_modes
    times = np.asarray(args.time, float)
    bad = times[~np.isfinite(times) | (times < 0) | (times > case.trajectory.duration)]
    if bad.size:
        raise ElastokinError(f"--time: expected instants in [0, {case.trajectory.duration:g}] s, "
                             f"got {bad[0]:g}")
    structures = instantaneous_structures(case, times)
    assembler = structures[2]
    if not 1 <= n_modes <= assembler.n_dof:
        raise ElastokinError(f"--n-modes: expected 1…{assembler.n_dof}, got {n_modes}")
    written = []
    if args.output is None and args.vtk is None:
        freq = frequencies_at(assembler, range(len(times)), n_modes, times)
    else:
        ds = to_modes_dataset(case, modal_analysis(case, times, n_modes, structures))
        freq = ds["natural_frequency"].values
        if args.output is not None:
            written.append(write_dataset(ds, args.output))
        if args.vtk is not None:
            from .present.vtk import write_vtk

            written.append(write_vtk(ds, args.vtk))
    print(f"natural frequencies of {case.name!r}, Hz ({assembler.n_dof} DOF)")
    print("mode " + "".join(f"{f't = {t:g} s':>14}" for t in times))
    for i in range(n_modes):
        print(f"{i + 1:4d} " + "".join(f"{f:14.3f}" for f in freq[:, i]))
    for path in written:
        print(f"-> {path}")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        {"run": _run, "modes": _modes}[args.command](args)
    except ElastokinError as exc:
        print(f"elastokin: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
