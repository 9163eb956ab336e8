"""The robot in 3-D, from a modes dataset (:func:`elastokin.solve.shapes.modes_dataset`) only:
its geometry at an instant (base, oscillating rods, flexible links, platform), undeformed or in
a mode shape drawn at a stated amplitude, the figure of the reference geometry with the first
mode shapes, and an animation of one mode.

The dataset's shapes are normalised to a unit largest displacement, so a mode is drawn with
its largest displacement at ``amplitude`` metres: :func:`display_amplitude`, a round tenth of
the robot's size unless given, is the scale printed on each panel and in the caption.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from ..io.netcdf import read_dataset
from .style import palette, save, theme

MODE_SHAPES_CAPTION = (
    "The robot at the start of its path (t = 0 s), drawn from its modes dataset "
    "(results/modes/base.nc): the base joints A_m (grey pentagon), the rigid oscillating "
    "rods (thick grey), the flexible expansion links from the cylinder exits to the spherical "
    "joints and the rigid platform; then its three lowest mode shapes over the undeformed robot "
    "(light grey), each drawn with its largest displacement at the amplitude printed on the "
    "panel, with its natural frequency and the share of its kinetic energy in the platform.")

#: The time dimensions of the datasets that hold the robot's geometry.
TIME_DIMS = ("modal_time",)

#: A round fraction of the robot's size: the amplitude at which a mode is drawn.
AMPLITUDE_FRACTION = 0.1


@dataclass(frozen=True)
class RobotOutline:
    """The robot's parts at one instant, fixed frame, m: base joints (n_l, 3), cylinder exits
    (n_l, 3), links' centre lines (n_l, n_s, 3) ending at the spherical joints, and B (3,)."""

    base: np.ndarray
    exits: np.ndarray
    links: np.ndarray
    centre: np.ndarray

    @property
    def joints(self) -> np.ndarray:
        return self.links[:, -1]

    def points(self) -> np.ndarray:
        return np.concatenate([self.base, self.exits, self.links.reshape(-1, 3),
                               self.centre[None]])


def _at(ds, name: str, k: int) -> np.ndarray:
    var = ds[name]
    for dim in TIME_DIMS:
        if dim in var.dims:
            var = var.isel({dim: k})
    return np.asarray(var.values, float)


def outline(ds, k: int = 0, mode: int | None = None, amplitude: float = 0.0) -> RobotOutline:
    """The robot at time index ``k`` of ``ds``: undeformed, or in mode number ``mode`` with its
    largest displacement at ``amplitude`` (m)."""
    base, exits = _at(ds, "base_point", k), _at(ds, "cylinder_exit", k)
    links, centre = _at(ds, "link_centre_line", k), _at(ds, "platform_position", k)
    if mode is not None:
        shape = ds.sel(mode=mode)
        links = links + amplitude * _at(shape, "link_deflection_shape", k)
        centre = centre + amplitude * _at(shape, "platform_translation_shape", k)
    return RobotOutline(base, exits, links, centre)


def display_amplitude(ds, k: int = 0) -> float:
    """The amplitude (m) at which the modes of ``ds`` are drawn: :data:`AMPLITUDE_FRACTION`
    of the robot's largest extent at time index ``k``, rounded to the nearest 1, 2 or 5 × 10ⁿ
    (on a log scale), so that the printed scale is a round number."""
    return robot_amplitude(outline(ds, k))


def robot_amplitude(robot: RobotOutline) -> float:
    """:data:`AMPLITUDE_FRACTION` of ``robot``'s largest extent, m, rounded to the nearest
    1, 2 or 5 × 10ⁿ (on a log scale)."""
    raw = AMPLITUDE_FRACTION * float(np.ptp(robot.points(), axis=0).max())
    exponent = math.floor(math.log10(raw))
    candidates = [m * 10.0**e for e in (exponent, exponent + 1) for m in (1, 2, 5)]
    return min(candidates, key=lambda a: abs(math.log(a / raw)))


def ring_order(points: np.ndarray) -> np.ndarray:
    """Indices that walk points (n, 3) that lie near a plane around their centroid."""
    centred = points - points.mean(axis=0)
    u, v = np.linalg.svd(centred)[2][:2]
    return np.argsort(np.arctan2(centred @ v, centred @ u))


def draw_robot(ax, robot: RobotOutline, colour, *, faded: bool = False, labels: bool = False):
    """Draw ``robot`` on 3-D axes ``ax``: base, rods, links, platform (``faded``: light, thin,
    for the undeformed robot under a shape; ``labels``: the limb names at the joints)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    alpha, grey = (0.35, "0.75") if faded else (1.0, "0.45")
    width = 0.6 if faded else 1.0
    ring = ring_order(robot.base)
    ax.add_collection3d(Poly3DCollection([robot.base[ring]], facecolor="0.85",
                                         edgecolor="0.6", alpha=0.4 * alpha, linewidths=0.5))
    for a, c, line in zip(robot.base, robot.exits, robot.links):
        ax.plot(*np.stack([a, c]).T, color=grey, lw=4 * width, alpha=alpha,
                solid_capstyle="round")
        ax.plot(*line.T, color=colour, lw=1.8 * width, alpha=alpha, marker="." if not faded
                else None, ms=3)
    joints = robot.joints[ring_order(robot.joints)]
    ax.add_collection3d(Poly3DCollection([joints], facecolor=colour, edgecolor=colour,
                                         alpha=0.25 * alpha, linewidths=width))
    ax.scatter(*robot.base.T, color="0.3", s=12 * width, alpha=alpha, depthshade=False)
    ax.scatter(*robot.centre, color=colour, s=14 * width, marker="x", alpha=alpha,
               depthshade=False)
    if labels:
        for name, s in zip(range(1, len(robot.base) + 1), robot.joints):
            ax.text(*(s + (0.04, 0.0, 0.03)), str(name), fontsize="x-small", color="0.1")


def _frame_axes(ax, robots, title: str):
    points = np.concatenate([r.points() for r in robots])
    low, high = points.min(axis=0), points.max(axis=0)
    pad = 0.05 * float((high - low).max())
    low, high = low - pad, high + pad
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_zlim(low[2], high[2])
    ax.set_box_aspect(high - low)          # equal scale on the three axes
    ax.view_init(elev=18, azim=-62)
    ax.set_xlabel("X (m)", labelpad=2)
    ax.set_ylabel("Y (m)", labelpad=2)
    ax.set_zlabel("Z (m)", labelpad=2)
    ax.tick_params(labelsize="x-small", pad=0)
    ax.set_title(title, fontsize="small")


def mode_title(ds, mode: int, k: int = 0, amplitude: float | None = None) -> str:
    """``mode 1: 91.8 Hz, platform 91 % of kinetic energy`` and, given the amplitude (m), a
    second line with the scale it is drawn at."""
    f = float(ds["natural_frequency"].sel(mode=mode).isel(modal_time=k))
    share = float(ds["platform_share"].sel(mode=mode).isel(modal_time=k))
    title = f"mode {mode}: {f:.1f} Hz, platform {100 * share:.0f} % of kinetic energy"
    if amplitude is not None:
        title += f"\nlargest displacement drawn as {amplitude * 1e3:g} mm"
    return title


def mode_shape_figure(ds, modes=(1, 2, 3), k: int = 0, amplitude: float | None = None):
    """The reference geometry and the mode shapes ``modes`` at time index ``k``, each drawn
    with its largest displacement at ``amplitude`` (m; default :func:`display_amplitude`)."""
    import matplotlib.pyplot as plt

    amplitude = display_amplitude(ds, k) if amplitude is None else amplitude
    colours = palette(len(modes) + 1)
    n = len(modes) + 1
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig = plt.figure(figsize=(5.4 * cols, 4.6 * rows), constrained_layout=True)
    t = float(ds["modal_time"].values[k])
    still = outline(ds, k)
    ax = fig.add_subplot(rows, cols, 1, projection="3d")
    draw_robot(ax, still, colours[0], labels=True)
    _frame_axes(ax, [still], f"reference geometry at t = {t:g} s (limbs 1–5)")
    for i, mode in enumerate(modes, start=2):
        ax = fig.add_subplot(rows, cols, i, projection="3d")
        moved = outline(ds, k, mode, amplitude)
        draw_robot(ax, still, "0.6", faded=True)
        draw_robot(ax, moved, colours[i - 1])
        _frame_axes(ax, [still, moved], mode_title(ds, mode, k, amplitude))
    return fig


def draw_mode_shapes(dataset, png, svg=None, modes=(1, 2, 3), dpi: int = 150):
    """Draw :func:`mode_shape_figure` of ``dataset`` (path or Dataset) at its first instant into
    ``png`` (and ``svg``); returns the paths written."""
    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    modes = [m for m in modes if m in ds["mode"].values]
    return _drawn(lambda: mode_shape_figure(ds, modes), "The robot and its lowest mode shapes",
                  ds, png, svg, dpi)


def _drawn(make_figure, title: str, ds, png, svg, dpi: int):
    """The figure of ``make_figure()`` in the report's style, titled ``title (case)``, saved
    to ``png`` (and ``svg``) and closed; returns the paths written."""
    import matplotlib.pyplot as plt

    with theme():
        fig = make_figure()
        fig.suptitle(f"{title} ({ds.attrs.get('case', '')})", fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths


def animate_mode(dataset, path, mode: int = 1, k: int = 0, amplitude: float | None = None,
                 frames: int = 24, fps: int = 12):
    """An animation of mode ``mode`` at time index ``k`` over one period, written to ``path``:
    a GIF (matplotlib's PillowWriter) or, for ``.mp4``, through ffmpeg where it is installed.

    Raises
    ------
    ValueError
        For ``.mp4`` without ffmpeg, or another suffix.
    """
    import matplotlib.pyplot as plt
    from matplotlib import animation

    from ..io.atomic import atomic_write

    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    suffix = os.path.splitext(str(path))[1].lower()
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif suffix == ".mp4" and animation.writers.is_available("ffmpeg"):
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise ValueError(f"animation: expected a .gif path (or .mp4 with ffmpeg installed), "
                         f"got {str(path)!r}")
    amplitude = display_amplitude(ds, k) if amplitude is None else amplitude
    still = outline(ds, k)
    extreme = [outline(ds, k, mode, s * amplitude) for s in (-1.0, 1.0)]
    with theme():
        fig = plt.figure(figsize=(5.4, 4.6))
        ax = fig.add_subplot(projection="3d")

        def frame(i):
            ax.cla()
            phase = math.sin(2 * math.pi * i / frames)
            draw_robot(ax, still, "0.6", faded=True)
            draw_robot(ax, outline(ds, k, mode, phase * amplitude), "C0")
            _frame_axes(ax, [still, *extreme], mode_title(ds, mode, k, amplitude))

        movie = animation.FuncAnimation(fig, frame, frames=frames)
        out = atomic_write(path, lambda tmp: movie.save(tmp, writer=writer))
    plt.close(fig)
    return out


def deformed_outline(ds, k: int = -1, scale: float = 1.0) -> RobotOutline:
    """The robot of a case dataset that keeps its centre lines (case key
    ``output.centre_line_every``) at kept instant ``k``, its elastic displacements multiplied
    by ``scale`` (1: true size; 0: undeformed)."""
    if "link_deflection" not in ds:
        raise ValueError("the case dataset keeps no centre lines: run it with "
                         "output.centre_line_every > 0")
    t = ds["centre_line_time"].values[k]
    links = ds["link_centre_line"].isel(centre_line_time=k).values
    links = links + scale * ds["link_deflection"].isel(centre_line_time=k).values
    centre = (ds["platform_position"].sel(time=t).values
              + scale * ds["displacement_error"].sel(time=t).values)
    return RobotOutline(ds["base_point"].values, ds["cylinder_exit"].isel(
        centre_line_time=k).values, links, centre)


def deformed_figure(ds, instants=(0, -1), amplitude: float | None = None):
    """The case's robot deformed at its kept instants ``instants`` (indices of
    ``centre_line_time``) over the undeformed robot, the displacements magnified so that the
    largest over these instants is drawn at ``amplitude`` (m; default a round tenth of the
    robot's size, :func:`robot_amplitude`); the factor is printed on each panel."""
    import matplotlib.pyplot as plt

    still = [deformed_outline(ds, k, 0.0) for k in instants]
    amplitude = robot_amplitude(still[0]) if amplitude is None else amplitude
    largest = max(float(np.abs(ds["link_deflection"].isel(centre_line_time=k)).max())
                  for k in instants) or 1.0
    factor = amplitude / largest
    fig = plt.figure(figsize=(5.4 * len(instants), 4.8), constrained_layout=True)
    for i, (k, base) in enumerate(zip(instants, still), start=1):
        ax = fig.add_subplot(1, len(instants), i, projection="3d")
        moved = deformed_outline(ds, k, factor)
        draw_robot(ax, base, "0.6", faded=True)
        draw_robot(ax, moved, "C3", labels=True)
        t = float(ds["centre_line_time"].values[k])
        _frame_axes(ax, [base, moved], f"t = {t:.3g} s: displacements × {factor:.3g}\n"
                    f"(largest {largest * 1e6:.3g} µm drawn as {amplitude * 1e3:g} mm)")
    return fig


def draw_deformed(dataset, png, svg=None, instants=(0, -1), dpi: int = 150):
    """Draw :func:`deformed_figure` of a case dataset (path or Dataset) into ``png`` (and
    ``svg``); returns the paths written."""
    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    return _drawn(lambda: deformed_figure(ds, instants), "The robot deformed along its path",
                  ds, png, svg, dpi)
