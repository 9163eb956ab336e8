"""Figures of the study, drawn from sweep datasets and their indicator tables only.

One function per figure kind (see :data:`elastokin.study.figures.FIGURE_KINDS`):

* along the path, from a sweep dataset without parameters (the base case): ``errors_time``
  (paper Fig. 2), ``stress_time`` (Fig. 6), ``frequencies_time`` (Fig. 10);
* against a sweep parameter, from the sweep's indicator table: ``errors`` (Figs. 3, 4, 5),
  ``stress`` (Figs. 7, 8, 9) and ``frequency`` (Figs. 11, 13; for a sweep of materials, Fig. 12,
  the first natural frequency along the path of each case, from the sweep dataset).

Axes are labelled with units (SI prefixes chosen from the data); every panel with several lines
or bar groups has a legend. :func:`draw_figure` draws one figure and writes it as PNG and SVG.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..io.netcdf import read_dataset
from ..io.tables import read_table
from ..quantities import (
    AXES,
    ERROR_QUANTITIES,
    QUANTITY_LABEL,
    ROTATION,
    ROTATION_UNITS,
    STATISTIC_LABEL,
    TRANSLATION_UNITS,
    pretty_units,
)
from ..study.figures import Figure
from .style import new_figure, palette, save, scaled, theme

# ---- along the path ------------------------------------------------------------------------


START_UP = 0.05
"""Fraction of the path at its start whose transient, where it dwarfs the rest, is drawn in an
inset of Fig. 2 rather than setting the whole panel's scale."""


def _dominates(values, late, factor: float = 3.0) -> bool:
    """Whether the start (``~late``) of ``values`` exceeds ``factor`` x their largest magnitude
    over the rest."""
    if late.all() or not late.any():
        return False
    rest = np.nanmax(np.abs(values[late]))
    return bool(np.nanmax(np.abs(values[~late])) > factor * rest > 0)


def errors_time(ds, spec: Figure | None = None):
    """Paper Fig. 2: the platform's displacement, velocity and acceleration errors vs time;
    translation components and magnitude (left), rotation components (right). A start-up
    transient that dwarfs the rest of a panel (:func:`_dominates`) is drawn in an inset."""
    fig, axes = new_figure(3, 2, (10, 8.5), sharex=True)
    t = ds["time"].values
    colors = palette(4)
    for row, quantity in enumerate(ERROR_QUANTITIES):
        for col, (da, comps, units) in enumerate((
                (ds[quantity], AXES, TRANSLATION_UNITS[quantity]),
                (ds[ROTATION[quantity]], [f"r{a}" for a in AXES], ROTATION_UNITS[quantity]))):
            ax = axes[row, col]
            values = da.transpose("time", "axis").values
            extra = ds[f"{quantity}_magnitude"].values if col == 0 else None
            shown_values = values if extra is None else np.column_stack([values, extra])
            late = t > START_UP * t[-1]
            startup = _dominates(shown_values, late)
            factor, shown = scaled(shown_values[late] if startup else shown_values, units)
            lines = [(values[:, k], {"color": colors[k], "lw": 1.0, "label": comp})
                     for k, comp in enumerate(comps)]
            if extra is not None:
                lines.append((extra, {"color": "black", "lw": 1.3, "label": "magnitude"}))
            for y, style_ in lines:
                ax.plot(t, y * factor, **style_)
            if startup:     # the start-up transient in an inset, the path at its own scale
                low, high = np.nanmin(shown_values[late]), np.nanmax(shown_values[late])
                pad = 0.08 * (high - low or abs(high) or 1.0)
                ax.set_ylim((low - pad) * factor, (high + pad) * factor)
                inset = ax.inset_axes([0.36, 0.52, 0.3, 0.42])
                early = ~late
                for y, style_ in lines:
                    inset.plot(t[early], y[early] * factor, **{**style_, "label": None})
                inset.set_title(f"start-up, t ≤ {START_UP * t[-1]:g} s", fontsize="x-small")
                inset.tick_params(labelsize="x-small")
            ax.set_ylabel(f"{QUANTITY_LABEL[quantity]} ({shown})")
            ax.legend(loc="lower left" if startup else "best", fontsize="small", ncol=2)
            if row == 0:
                ax.set_title("translation of B" if col == 0 else "rotation")
    for ax in axes[-1]:
        ax.set_xlabel(f"time ({ds['time'].attrs.get('units', 's')})")
    return fig


def stress_time(ds, spec: Figure | None = None):
    """Paper Fig. 6: the largest equivalent stress along each limb's link vs time."""
    da = ds["max_equivalent_stress"]
    fig, axes = new_figure(1, 1, (8, 4.5))
    ax = axes[0, 0]
    factor, shown = scaled(da.values, da.attrs.get("units", "Pa"))
    colors = palette(da.sizes["limb"])
    t = ds["time"].values
    for k, limb in enumerate(da["limb"].values):
        ax.plot(t, da.sel(limb=limb).values * factor, color=colors[k], lw=1.2,
                label=f"limb {limb}")
    ax.set_xlabel(f"time ({ds['time'].attrs.get('units', 's')})")
    ax.set_ylabel(f"max equivalent stress along the link ({shown})")
    ax.legend(loc="best", ncol=min(5, da.sizes["limb"]), fontsize="small")
    return fig


def frequencies_time(ds, spec: Figure | None = None):
    """Paper Fig. 10: the lowest natural frequencies at the sampled instants of the path."""
    import seaborn as sns

    da = ds["natural_frequency"]
    fig, axes = new_figure(1, 1, (8, 5))
    ax = axes[0, 0]
    colors = sns.color_palette("husl", da.sizes["mode"])
    t = ds["modal_time"].values
    for k, mode in enumerate(da["mode"].values):
        ax.plot(t, da.sel(mode=mode).values, color=colors[k], marker="o", ms=2.5, lw=1.2,
                label=f"mode {mode}")
    ax.set_xlabel(f"time ({ds['modal_time'].attrs.get('units', 's')})")
    ax.set_ylabel(f"natural frequency ({da.attrs.get('units', 'Hz')})")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    return fig


# ---- against a parameter -------------------------------------------------------------------


def _axis_label(spec: Figure) -> str:
    units = spec.axis.get("units", "")
    return spec.axis["long_name"] + (f" ({pretty_units(units)})" if units else "")


def _frame(table, spec: Figure, quantity: str, statistic: str):
    """Rows of one indicator, with the displayed parameter column ``x`` (scaled)."""
    rows = table[(table["quantity"] == quantity) & (table["statistic"] == statistic)].copy()
    x = spec.axis["parameter"]
    if spec.axis.get("numeric", True):
        rows["x"] = rows[x].astype(float) * spec.axis.get("scale", 1.0)
    else:
        rows["x"] = rows[x].astype(str)
    return rows


def _category_order(table, column):
    """Categories in the order of the table (the configuration's order)."""
    return list(dict.fromkeys(table[column].astype(str)))


def _draw(ax, rows, spec: Figure, y: str, hue: str | None, hue_order=None, legend_title=None):
    """A line per hue level vs a numeric parameter, or grouped bars vs a categorical one. Each
    point and bar is one case: no estimator, no error bar (there is no sample to draw it from)."""
    import seaborn as sns

    n_hue = rows[hue].nunique() if hue else 1
    colours = palette(n_hue) if hue else None
    if spec.axis.get("numeric", True):
        sns.lineplot(data=rows, x="x", y=y, hue=hue, hue_order=hue_order, palette=colours,
                     marker="o", ax=ax, legend=bool(hue), estimator=None,
                     color=None if hue else palette(1)[0])
    else:
        order = _category_order(rows, "x")
        sns.barplot(data=rows, x="x", y=y, hue=hue, hue_order=hue_order, order=order,
                    palette=colours, ax=ax, legend=bool(hue), errorbar=None,
                    color=None if hue else palette(1)[0])
    if hue and ax.get_legend() is not None:
        ax.legend(title=legend_title or hue.replace("_", " "), fontsize="small",
                  title_fontsize="small")
    ax.set_xlabel(_axis_label(spec))


def errors(table, spec: Figure, ds=None):
    """Paper Figs. 3, 4, 5: mean, RMS and max of each platform error vs the parameter."""
    stats = ("mean", "rms", "max")
    fig, axes = new_figure(3, 3, (11, 8.5))
    hue = spec.hue
    hue_order = _category_order(table, hue) if hue else None
    for i, quantity in enumerate(ERROR_QUANTITIES):
        for j, stat in enumerate(stats):
            ax = axes[i, j]
            rows = _frame(table, spec, quantity, stat)
            factor, shown = scaled(rows["value"], rows["units"].iloc[0])
            rows["y"] = rows["value"] * factor
            _draw(ax, rows, spec, "y", hue, hue_order)
            ax.set_ylabel(f"{STATISTIC_LABEL[stat]} {QUANTITY_LABEL[quantity]} ({shown})")
            if i < 2:
                ax.set_xlabel("")
            if hue and not (i == 0 and j == 0) and ax.get_legend() is not None:
                ax.get_legend().remove()
    return fig


def stress(table, spec: Figure, ds=None):
    """Paper Figs. 7, 8, 9: mean and max equivalent stress of each limb vs the parameter.

    A numeric parameter: a line per limb (one column per level of a second parameter); a
    categorical one: bars per limb grouped by the parameter, one column per level of the other.
    """
    facet = spec.hue
    levels = _category_order(table, facet) if facet else [None]
    fig, axes = new_figure(2, len(levels), (4.2 * len(levels) + 2.5, 7.5), sharey="row")
    for i, stat in enumerate(("mean", "max")):
        rows_all = _frame(table, spec, "equivalent_stress", stat)
        factor, shown = scaled(rows_all["value"], "Pa")
        rows_all["y"] = rows_all["value"] * factor
        rows_all["limb"] = "limb " + rows_all["limb"].astype(str)
        for j, level in enumerate(levels):
            ax = axes[i, j]
            rows = rows_all if level is None else rows_all[rows_all[facet].astype(str) == level]
            if spec.axis.get("numeric", True):
                import seaborn as sns

                sns.lineplot(data=rows, x="x", y="y", hue="limb", style="limb", markers=True,
                             palette=palette(rows["limb"].nunique()),
                             estimator=None, ax=ax)
                ax.set_xlabel(_axis_label(spec))
                ax.legend(title="limb", fontsize="small", title_fontsize="small")
            else:
                import seaborn as sns

                order = _category_order(rows, "x")
                sns.barplot(data=rows, x="limb", y="y", hue="x", hue_order=order, ax=ax,
                            palette=palette(len(order)), errorbar=None)
                ax.set_xlabel("limb")
                ax.legend(title=spec.axis["long_name"], fontsize="small",
                          title_fontsize="small")
            ax.set_ylabel(f"{stat} equivalent stress ({shown})")
            if level is not None:
                ax.set_title(f"{facet.replace('_', ' ')}: {level}")
            if j > 0 and ax.get_legend() is not None:
                ax.get_legend().remove()
    return fig


def frequency(table, spec: Figure, ds=None):
    """Paper Figs. 11, 13: the first natural frequency (mean along the path, band min–max) vs a
    numeric parameter; Fig. 12: for a categorical one (materials), the first natural frequency
    along the path of every case, from the sweep dataset ``ds``."""
    categorical = not spec.axis.get("numeric", True)
    if categorical:
        if ds is None:
            raise ValueError("a frequency figure of a categorical sweep needs the sweep dataset")
        # one panel per level of the second parameter, a line per level of the first: nine
        # lines on one axes cross each other unreadably
        x, hue = spec.axis["parameter"], spec.hue
        f1 = ds["natural_frequency"].sel(mode=1)
        x_levels = [str(v) for v in ds[x].values]
        colors = palette(len(x_levels))
        hue_levels = [str(v) for v in ds[hue].values] if hue else [None]
        fig, axes = new_figure(1, len(hue_levels), (10, 4.2), sharey=True)
        for j, hv in enumerate(hue_levels):
            ax = axes[0, j]
            for i, xv in enumerate(x_levels):
                sel = {x: ds[x].values[i]}
                if hv is not None:
                    sel[hue] = ds[hue].values[j]
                ax.plot(ds["modal_time"].values, f1.sel(sel).values, color=colors[i],
                        marker="o", ms=2, lw=1.3, label=f"{spec.axis['long_name']} {xv}")
            if hv is not None:
                ax.set_title(f"{ds[hue].attrs.get('long_name', hue)} {hv}", fontsize="small")
            ax.set_xlabel(f"time ({ds['modal_time'].attrs.get('units', 's')})")
            ax.set_ylabel("first natural frequency (Hz)")
        axes[0, 0].legend(loc="best", fontsize="small")
        return fig
    fig, axes = new_figure(1, 1, (8, 5))
    ax = axes[0, 0]
    hue = spec.hue
    levels = _category_order(table, hue) if hue else [None]
    colors = palette(max(len(levels), 1))
    mean = _frame(table, spec, "first_natural_frequency", "mean")
    low = _frame(table, spec, "first_natural_frequency", "min")
    high = _frame(table, spec, "first_natural_frequency", "max")
    def pick(rows, level):
        rows = rows if level is None else rows[rows[hue].astype(str) == level]
        return rows.sort_values("x")

    for k, level in enumerate(levels):
        m, lo, hi = pick(mean, level), pick(low, level), pick(high, level)
        suffix = f" ({hue.replace('_', ' ')} {level})" if level is not None else ""
        ax.plot(m["x"], m["value"], marker="o", color=colors[k], label="mean along the path"
                + suffix)
        ax.fill_between(lo["x"], lo["value"].to_numpy(), hi["value"].to_numpy(),
                        color=colors[k], alpha=0.2, label="min to max along the path" + suffix)
    ax.set_xlabel(_axis_label(spec))
    ax.set_ylabel("first natural frequency (Hz)")
    ax.legend(loc="best", fontsize="small")
    return fig


KINDS = {"errors_time": errors_time, "stress_time": stress_time,
         "frequencies_time": frequencies_time, "errors": errors, "stress": stress,
         "frequency": frequency}


def draw_figure(spec: Figure | dict, sweep, table, png, svg=None, dpi: int = 150):
    """Draw figure ``spec`` from its sweep dataset (or path) and the sweep's indicator table
    (DataFrame or CSV path); write it to ``png`` (and ``svg``). Returns the matplotlib figure's
    file paths."""
    if isinstance(spec, dict):
        spec = Figure(**spec)
    import matplotlib.pyplot as plt

    ds = read_dataset(sweep) if isinstance(sweep, (str, os.PathLike)) else sweep
    if isinstance(table, (str, os.PathLike)):
        table = read_table(table)
    with theme():
        draw = KINDS[spec.kind]
        fig = draw(ds, spec) if spec.kind.endswith("_time") else draw(table, spec, ds)
        number = f"Fig. {spec.number}: " if spec.number else ""
        fig.suptitle(number + spec.title, fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths


def draw_figures(specs, sweep, table, pngs, svgs=None, dpi: int = 150) -> list[Path]:
    """Draw several figures of one sweep, reading its dataset and table once: ``specs[i]``
    into ``pngs[i]`` (and ``svgs[i]``). Returns the paths written."""
    if len(pngs) != len(specs) or (svgs is not None and len(svgs) != len(specs)):
        raise ValueError(f"draw_figures: expected one PNG (and SVG) path per figure "
                         f"({len(specs)}), got {len(pngs)} PNG and "
                         f"{'no' if svgs is None else len(svgs)} SVG paths")
    ds = read_dataset(sweep) if isinstance(sweep, (str, os.PathLike)) else sweep
    if isinstance(table, (str, os.PathLike)):
        table = read_table(table)
    paths = []
    for k, spec in enumerate(specs):
        paths += draw_figure(spec, ds, table, pngs[k], None if svgs is None else svgs[k], dpi)
    return paths
