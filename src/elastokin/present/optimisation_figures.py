"""The figure of a design optimisation, from its designs' dataset (and the chosen design's and
the base case's datasets) only."""

from __future__ import annotations

import os

import numpy as np

from ..io.netcdf import read_dataset
from .style import new_figure, palette, save, theme

OPTIMISATION_CAPTION = (
    "Design optimisation of the links (pymoo, NSGA-II survival). Left: every evaluated design, "
    "link mass against the platform's peak displacement error along the path; crosses violate "
    "a constraint (peak stress above the allowable stress over the safety factor, or lowest "
    "first natural frequency below its limit), dots are feasible, coloured by link material; "
    "the line joins the Pareto front of the feasible designs, the star is the chosen design "
    "(the front's knee) and the diamond the base case. Right: the chosen design's displacement error along the path against "
    "the base case's.")


def _load(item):
    return read_dataset(item) if isinstance(item, (str, os.PathLike)) else item


def optimisation_figure(ds, optimum=None, base_case=None):
    """The designs in the objective plane (left) and the error histories (right)."""
    fig, axes = new_figure(1, 2, (11, 4.6))
    ax = axes[0, 0]
    materials = sorted({str(m) for m in ds["link_material_name"].values})
    colors = dict(zip(materials, palette(max(len(materials), 2))))
    mass = ds["link_mass"].values
    error = ds["peak_displacement_error"].values * 1e6
    feasible = ds["feasible"].values.astype(bool)
    front = ds["pareto"].values.astype(bool)
    material = np.array([str(m) for m in ds["link_material_name"].values])
    ax.scatter(mass[~feasible], error[~feasible], marker="x", color="0.6", s=18,
               label="violates a constraint")
    for name in materials:
        pick = feasible & (material == name)
        ax.scatter(mass[pick], error[pick], color=colors[name], s=16, label=f"{name} links")
    order = np.argsort(mass[front])
    ax.plot(mass[front][order], error[front][order], color="black", lw=1.0,
            label="Pareto front")
    k = int(ds.attrs["chosen_design"])
    if k >= 0:
        ax.scatter([mass[k]], [error[k]], marker="*", s=180, color="crimson", zorder=5,
                   label="chosen design")
    if base_case is not None and "base_link_mass" in ds.attrs:
        base = _load(base_case)
        ax.scatter([ds.attrs["base_link_mass"]],
                   [float(base["displacement_error_magnitude"].max()) * 1e6], marker="D",
                   s=50, facecolor="none", edgecolor="black", zorder=5, label="base case")
    ax.set_xlabel("link mass (kg)")
    ax.set_ylabel("peak displacement error (µm)")
    ax.set_yscale("log")
    ax.legend(fontsize="x-small")
    ax.set_title("designs and the Pareto front", fontsize="small")

    ax = axes[0, 1]
    for label, item, color in (("base case", base_case, "0.3"),
                               ("chosen design", optimum, "crimson")):
        if item is None:
            continue
        case = _load(item)
        ax.plot(case["time"].values, case["displacement_error_magnitude"].values * 1e6,
                color=color, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("|displacement error| of B (µm)")
    ax.legend(fontsize="x-small")
    ax.set_title("along the path", fontsize="small")
    return fig


def draw_optimisation(dataset, png, svg=None, optimum=None, base_case=None, dpi: int = 150):
    """Draw the optimisation figure of ``dataset`` (path or Dataset) into ``png`` (and
    ``svg``); with the chosen design's and the base case's datasets on the right."""
    import matplotlib.pyplot as plt

    ds = _load(dataset)
    with theme():
        fig = optimisation_figure(ds, optimum, base_case)
        fig.suptitle("Design optimisation: link mass against displacement error",
                     fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths
