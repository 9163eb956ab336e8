"""The robot's mesh at one instant and its mode shapes as a VTK file for ParaView (meshio), from
a modes dataset (:func:`elastokin.solve.shapes.modes_dataset`) only.

Points, in this order: the base joints A_m (n_l), the links' stations from the cylinder exit
to the spherical joint (n_l × n_s, limb by limb) and the platform's reference point B (1).
Cells: a line per oscillating rod (A_m to the cylinder exit), the line segments of each link
between its stations, and a fan of triangles from B over the spherical joints (the platform).
Point data ``mode_<k>``: the normalised shape of mode k (dimensionless, unit largest
displacement; zero at the base joints, whose rods are rigid), to be shown with ParaView's
"Warp By Vector"; ``limb``: the limb number of each point (0 for B). The frequencies are those
of the dataset (and of the table ``elastokin modes`` prints).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import OutputPathError
from ..io.atomic import atomic_write
from ..io.netcdf import read_dataset
from .robot import outline, ring_order

#: The VTK formats written (meshio picks the writer from the suffix).
VTK_SUFFIXES = (".vtu", ".vtk")


def robot_mesh(ds, k: int = 0):
    """The :class:`meshio.Mesh` of the robot at time index ``k`` of the modes dataset ``ds``,
    with every mode shape as point data (see the module notes)."""
    import meshio

    robot = outline(ds, k)
    n_l, n_s = robot.links.shape[:2]
    points = np.concatenate([robot.base, robot.links.reshape(-1, 3), robot.centre[None]])
    station = n_l + np.arange(n_l * n_s).reshape(n_l, n_s)       # point index of each station
    centre = len(points) - 1
    rods = np.stack([np.arange(n_l), station[:, 0]], axis=1)
    segments = np.stack([station[:, :-1].ravel(), station[:, 1:].ravel()], axis=1)
    ring = station[ring_order(robot.joints), -1]
    fan = np.stack([np.full(n_l, centre), ring, np.roll(ring, -1)], axis=1)
    point_data = {"limb": np.concatenate([np.arange(1, n_l + 1), np.repeat(np.arange(1, n_l + 1),
                                                                              n_s), [0]])}
    for mode in ds["mode"].values:
        shape = ds.sel(mode=mode).isel(modal_time=k)
        point_data[f"mode_{int(mode)}"] = np.concatenate([
            np.zeros((n_l, 3)), shape["link_deflection_shape"].values.reshape(-1, 3),
            shape["platform_translation_shape"].values[None]])
    return meshio.Mesh(points, [("line", np.concatenate([rods, segments])), ("triangle", fan)],
                       point_data=point_data)


def check_vtk_path(path) -> Path:
    """Refuse a VTK path whose suffix names no format written here (before any work).

    Raises
    ------
    OutputPathError
        One line naming the path and the suffixes accepted.
    """
    path = Path(path)
    if path.suffix.lower() not in VTK_SUFFIXES:
        raise OutputPathError(f"--vtk: expected a {' or '.join(VTK_SUFFIXES)} file, got {str(path)!r}")
    return path


def write_vtk(dataset, path, k: int = 0) -> Path:
    """Write the robot's mesh at time index ``k`` of ``dataset`` (modes dataset or its path)
    with its mode shapes to ``path`` (``.vtu``: VTK XML, ``.vtk``: legacy), atomically."""
    import meshio

    path = check_vtk_path(path)
    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    mesh = robot_mesh(ds, k)
    file_format = "vtu" if path.suffix.lower() == ".vtu" else "vtk"
    return atomic_write(path, lambda tmp: meshio.write(tmp, mesh, file_format=file_format))
