"""The figure of a sensitivity study, from its dataset of Sobol indices only."""

from __future__ import annotations

import os

import numpy as np

from ..io.netcdf import read_dataset
from .style import new_figure, palette, save, theme

SENSITIVITY_CAPTION = (
    "Sobol indices of each output over the ranges of the sensitivity study (Saltelli sampling, "
    "SALib). Top: first-order (the share of the output's variance that the parameter explains "
    "alone) and total indices (with all its interactions) at the largest sample, with their "
    "bootstrap confidence intervals. Bottom: the total indices against the base sample size N, "
    "to show whether they have converged (the intervals shrink as 1/√N).")


def sensitivity_figure(ds):
    """Bars of the first-order and total indices per output (top) and the total indices
    against the base sample size (bottom)."""
    outputs = [str(o) for o in ds["output"].values]
    params = [str(p) for p in ds["parameter"].values]
    fig, axes = new_figure(2, len(outputs), (3.2 * len(outputs) + 1, 6.5))
    colors = palette(max(len(params), 2))
    x = np.arange(len(params))
    last = ds.isel(base_samples=-1)
    for j, output in enumerate(outputs):
        ax = axes[0, j]
        sel = last.sel(output=output)
        ax.bar(x - 0.2, sel["first_order"].values, 0.4, yerr=sel["first_order_confidence"].values,
               color=colors[0], label="first order", capsize=2)
        ax.bar(x + 0.2, sel["total"].values, 0.4, yerr=sel["total_confidence"].values,
               color=colors[1], label="total", capsize=2)
        ax.set_xticks(x, params, rotation=60, ha="right", fontsize="small")
        ax.set_title(str(ds["output_long_name"].sel(output=output).values), fontsize="small")
        ax.set_ylabel("Sobol index (1)")
        ax.legend(loc="best", fontsize="x-small")
        ax = axes[1, j]
        for k, p in enumerate(params):
            v = ds["total"].sel(output=output, parameter=p)
            c = ds["total_confidence"].sel(output=output, parameter=p)
            n = ds["base_samples"].values
            ax.errorbar(n, v.values, yerr=c.values, color=colors[k % len(colors)], marker="o",
                        capsize=2, label=p)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("base sample size N (1)")
        ax.set_ylabel("total Sobol index (1)")
        if j == 0:
            ax.legend(loc="best", fontsize="x-small")
    return fig


def draw_sensitivity(dataset, png, svg=None, dpi: int = 150):
    """Draw the sensitivity figure of ``dataset`` (path or Dataset) into ``png`` (and ``svg``).
    Returns the paths written."""
    import matplotlib.pyplot as plt

    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    with theme():
        fig = sensitivity_figure(ds)
        fig.suptitle("Global sensitivity: Sobol indices of the outputs", fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths
