"""The figure of a workspace map, from its dataset (and the study's path, from the base case's
dataset) only."""

from __future__ import annotations

import os

import numpy as np

from ..io.netcdf import read_dataset
from ..quantities import pretty_units
from .style import new_figure, save, scaled, theme

WORKSPACE_CAPTION = (
    "The structure at rest over a grid of platform positions (B's height from the R-P-S "
    "constraint, the base case's orientation): first natural frequency, smallest translational "
    "stiffness of the platform, static platform displacement under gravity, peak link stress "
    "under gravity and the wrench matrix's condition number; blank where a pose is outside the "
    "stroke, off the R-P-S plane or near a singularity. The line is the study's path.")

PANELS = (
    ("first natural frequency", lambda ds: ds["natural_frequency"].sel(mode=1), "Hz"),
    ("smallest translational stiffness", lambda ds: ds["min_translational_stiffness"], "N/m"),
    ("static displacement |Δp|",
     lambda ds: np.sqrt((ds["static_displacement"] ** 2).sum("axis", skipna=False)), "m"),
    ("peak static stress", lambda ds: ds["peak_static_stress"], "Pa"),
    ("condition number", lambda ds: ds["condition_number"].where(ds["mask"] != 1), "1"),
)


def workspace_figure(ds, path_xy=None):
    """Heat maps of the map's quantities over (x, y), with the study's path over them."""
    fig, axes = new_figure(2, 3, (13, 7.5))
    x, y = ds["x"].values, ds["y"].values
    for ax, (title, get, units) in zip(axes.ravel(), PANELS):
        values = np.asarray(get(ds).transpose("y", "x").values, float)
        factor, shown = scaled(values, units)
        mesh = ax.pcolormesh(x, y, values * factor, shading="nearest", cmap="viridis")
        bar = fig.colorbar(mesh, ax=ax)
        bar.set_label(f"{title} ({pretty_units(shown)})" if shown and shown != "1" else title)
        if path_xy is not None:
            ax.plot(path_xy[:, 0], path_xy[:, 1], color="white", lw=1.5, label="study path")
            ax.legend(loc="upper right", fontsize="x-small")
        ax.set_xlabel("x of B (m)")
        ax.set_ylabel("y of B (m)")
        ax.set_title(title, fontsize="small")
        ax.set_aspect("equal")
    axes.ravel()[-1].set_axis_off()
    return fig


def draw_workspace(dataset, png, svg=None, base_case=None, dpi: int = 150):
    """Draw the workspace figure of ``dataset`` (path or Dataset) into ``png`` (and ``svg``);
    the path of ``base_case`` (its dataset) over the maps when given."""
    import matplotlib.pyplot as plt

    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    path_xy = None
    if base_case is not None:
        base = read_dataset(base_case) if isinstance(base_case, (str, os.PathLike)) else base_case
        path_xy = base["platform_position"].values[:, :2]
    with theme():
        fig = workspace_figure(ds, path_xy)
        fig.suptitle("Workspace map: the structure at rest over the platform positions",
                     fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths
