"""Figures of the study, drawn from sweep datasets and their indicator tables only.

One function per figure kind (see :data:`elastokin.study.FIGURE_KINDS`):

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

from .atomic import atomic_write
from .study import ERROR_QUANTITIES, Figure, read_table, si_scale

_QUANTITY_LABEL = {"displacement_error": "displacement error", "velocity_error": "velocity error",
                   "acceleration_error": "acceleration error"}
_TRANSLATION_UNITS = {"displacement_error": "m", "velocity_error": "m/s",
                      "acceleration_error": "m/s^2"}
_ROTATION_UNITS = {"displacement_error": "rad", "velocity_error": "rad/s",
                   "acceleration_error": "rad/s^2"}
_STATISTIC_LABEL = {"mean": "mean", "rms": "RMS", "max": "max", "min": "min"}
PALETTE = "colorblind"
"""seaborn palette of categorical lines (every level visible)."""


def _pretty(units: str) -> str:
    return units.replace("^2", "²").replace("^3", "³")


def _scale(values, units: str) -> tuple[float, str]:
    """Factor and displayed units for data ``values`` in ``units`` (SI prefix from the max)."""
    values = np.asarray(values, float)
    finite = np.abs(values[np.isfinite(values)])
    peak = float(finite.max()) if finite.size else 0.0
    factor, shown = si_scale(peak, units)
    return factor, _pretty(shown)


def _style():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import seaborn as sns

    return sns.axes_style("whitegrid"), sns.plotting_context("paper", font_scale=1.1)


def _new_figure(nrows, ncols, size, **kw):
    import matplotlib.pyplot as plt

    return plt.subplots(nrows, ncols, figsize=size, squeeze=False, constrained_layout=True, **kw)


# ---- along the path ------------------------------------------------------------------------


def errors_time(ds, spec: Figure | None = None):
    """Paper Fig. 2: the platform's displacement, velocity and acceleration errors vs time;
    translation components and magnitude (left), rotation components (right)."""
    import seaborn as sns

    fig, axes = _new_figure(3, 2, (10, 8.5), sharex=True)
    t = ds["time"].values
    colors = sns.color_palette(PALETTE, 4)
    for row, quantity in enumerate(ERROR_QUANTITIES):
        da = ds[quantity]
        for col, (comps, units) in enumerate(((("x", "y", "z"), _TRANSLATION_UNITS[quantity]),
                                              (("rx", "ry", "rz"), _ROTATION_UNITS[quantity]))):
            ax = axes[row, col]
            values = da.sel(component=list(comps)).values
            extra = ds[f"{quantity}_magnitude"].values if col == 0 else None
            factor, shown = _scale(values if extra is None else extra, units)
            for k, comp in enumerate(comps):
                ax.plot(t, values[:, k] * factor, color=colors[k], lw=1.0, label=comp)
            if extra is not None:
                ax.plot(t, extra * factor, color="black", lw=1.3, label="magnitude")
            ax.set_ylabel(f"{_QUANTITY_LABEL[quantity]} ({shown})")
            ax.legend(loc="best", fontsize="small", ncol=2)
            if row == 0:
                ax.set_title("translation of B" if col == 0 else "rotation")
    for ax in axes[-1]:
        ax.set_xlabel(f"time ({ds['time'].attrs.get('units', 's')})")
    return fig


def stress_time(ds, spec: Figure | None = None):
    """Paper Fig. 6: the largest equivalent stress along each limb's link vs time."""
    import seaborn as sns

    da = ds["max_equivalent_stress"]
    fig, axes = _new_figure(1, 1, (8, 4.5))
    ax = axes[0, 0]
    factor, shown = _scale(da.values, da.attrs.get("units", "Pa"))
    colors = sns.color_palette(PALETTE, da.sizes["limb"])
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
    fig, axes = _new_figure(1, 1, (8, 5))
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
    return spec.axis["long_name"] + (f" ({_pretty(units)})" if units else "")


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
    palette = sns.color_palette(PALETTE, n_hue) if hue else None
    if spec.axis.get("numeric", True):
        sns.lineplot(data=rows, x="x", y=y, hue=hue, hue_order=hue_order, palette=palette,
                     marker="o", ax=ax, legend=bool(hue), estimator=None,
                     color=None if hue else sns.color_palette(PALETTE)[0])
    else:
        order = _category_order(rows, "x")
        sns.barplot(data=rows, x="x", y=y, hue=hue, hue_order=hue_order, order=order,
                    palette=palette, ax=ax, legend=bool(hue), errorbar=None,
                    color=None if hue else sns.color_palette(PALETTE)[0])
    if hue and ax.get_legend() is not None:
        ax.legend(title=legend_title or hue.replace("_", " "), fontsize="small",
                  title_fontsize="small")
    ax.set_xlabel(_axis_label(spec))


def errors(table, spec: Figure, ds=None):
    """Paper Figs. 3, 4, 5: mean, RMS and max of each platform error vs the parameter."""
    stats = ("mean", "rms", "max")
    fig, axes = _new_figure(3, 3, (11, 8.5))
    hue = spec.hue
    hue_order = _category_order(table, hue) if hue else None
    for i, quantity in enumerate(ERROR_QUANTITIES):
        for j, stat in enumerate(stats):
            ax = axes[i, j]
            rows = _frame(table, spec, quantity, stat)
            factor, shown = _scale(rows["value"], rows["units"].iloc[0])
            rows["y"] = rows["value"] * factor
            _draw(ax, rows, spec, "y", hue, hue_order)
            ax.set_ylabel(f"{_STATISTIC_LABEL[stat]} {_QUANTITY_LABEL[quantity]} ({shown})")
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
    fig, axes = _new_figure(2, len(levels), (4.2 * len(levels) + 2.5, 7.5), sharey="row")
    for i, stat in enumerate(("mean", "max")):
        rows_all = _frame(table, spec, "equivalent_stress", stat)
        factor, shown = _scale(rows_all["value"], "Pa")
        rows_all["y"] = rows_all["value"] * factor
        rows_all["limb"] = "limb " + rows_all["limb"].astype(str)
        for j, level in enumerate(levels):
            ax = axes[i, j]
            rows = rows_all if level is None else rows_all[rows_all[facet].astype(str) == level]
            if spec.axis.get("numeric", True):
                import seaborn as sns

                sns.lineplot(data=rows, x="x", y="y", hue="limb", style="limb", markers=True,
                             palette=sns.color_palette(PALETTE, rows["limb"].nunique()),
                             estimator=None, ax=ax)
                ax.set_xlabel(_axis_label(spec))
                ax.legend(title="limb", fontsize="small", title_fontsize="small")
            else:
                import seaborn as sns

                order = _category_order(rows, "x")
                sns.barplot(data=rows, x="limb", y="y", hue="x", hue_order=order, ax=ax,
                            palette=sns.color_palette(PALETTE, len(order)), errorbar=None)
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
    import seaborn as sns

    categorical = not spec.axis.get("numeric", True)
    fig, axes = _new_figure(1, 1, (10.5, 5) if categorical else (8, 5))
    ax = axes[0, 0]
    if categorical:
        if ds is None:
            raise ValueError("a frequency figure of a categorical sweep needs the sweep dataset")
        x, hue = spec.axis["parameter"], spec.hue
        f1 = ds["natural_frequency"].sel(mode=1)
        x_levels = [str(v) for v in ds[x].values]
        colors = sns.color_palette(PALETTE, len(x_levels))
        styles = ["-", "--", ":", "-."]
        hue_levels = [str(v) for v in ds[hue].values] if hue else [None]
        for i, xv in enumerate(x_levels):
            for j, hv in enumerate(hue_levels):
                sel = {x: ds[x].values[i]}
                if hv is not None:
                    sel[hue] = ds[hue].values[j]
                label = f"{spec.axis['long_name']} {xv}" + (
                    f", {ds[hue].attrs.get('long_name', hue)} {hv}" if hv else "")
                ax.plot(ds["modal_time"].values, f1.sel(sel).values, color=colors[i],
                        ls=styles[j % len(styles)], marker="o", ms=2, lw=1.3, label=label)
        ax.set_xlabel(f"time ({ds['modal_time'].attrs.get('units', 's')})")
        ax.set_ylabel("first natural frequency (Hz)")
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
        return fig
    hue = spec.hue
    levels = _category_order(table, hue) if hue else [None]
    colors = sns.color_palette(PALETTE, max(len(levels), 1))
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


# ---- one figure, two files -----------------------------------------------------------------


def _save(fig, png, svg, dpi: int) -> list[Path]:
    """Write the figure as PNG (and SVG), each atomically (a crash never leaves a partial
    image). Returns the paths written.

    The PNG is opaque RGB (the figures have a white background; without an alpha channel the
    PDF report embeds it without splitting off a mask), drawn once at ``dpi``. The layout the
    constrained-layout engine finds for that drawing is kept for the SVG: the engine works in
    figure fractions, so it would find the same layout again, at the cost of a second pass.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    canvas = FigureCanvasAgg(fig)
    screen_dpi = fig.dpi
    fig.set_dpi(dpi)
    try:
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
    finally:
        fig.set_dpi(screen_dpi)
    alpha = rgba[..., 3:].astype(float) / 255.0
    rgb = (rgba[..., :3] * alpha + 255.0 * (1.0 - alpha)).round().astype(np.uint8)
    image = Image.fromarray(rgb, mode="RGB")
    paths = [atomic_write(png, lambda tmp: image.save(tmp, format="png", dpi=(dpi, dpi)))]
    if svg is not None:
        fig.set_layout_engine("none")
        paths.append(atomic_write(svg, lambda tmp: fig.savefig(tmp, metadata={"Date": None})))
    return paths


def draw_figure(spec: Figure | dict, sweep, table, png, svg=None, dpi: int = 150):
    """Draw figure ``spec`` from its sweep dataset (or path) and the sweep's indicator table
    (DataFrame or CSV path); write it to ``png`` (and ``svg``). Returns the matplotlib figure's
    file paths."""
    from .dataset import read_dataset

    if isinstance(spec, dict):
        spec = Figure(**spec)
    (axes_style, context) = _style()
    import matplotlib.pyplot as plt

    ds = read_dataset(sweep) if isinstance(sweep, (str, os.PathLike)) else sweep
    if isinstance(table, (str, os.PathLike)):
        table = read_table(table)
    with axes_style, context:
        draw = KINDS[spec.kind]
        fig = draw(ds, spec) if spec.kind.endswith("_time") else draw(table, spec, ds)
        number = f"Fig. {spec.number}: " if spec.number else ""
        fig.suptitle(number + spec.title, fontsize="large")
        paths = _save(fig, png, svg, dpi)
    plt.close(fig)
    return paths


def draw_figures(specs, sweep, table, pngs, svgs=None, dpi: int = 150) -> list[Path]:
    """Draw several figures of one sweep, reading its dataset and table once: ``specs[i]``
    into ``pngs[i]`` (and ``svgs[i]``). Returns the paths written."""
    from .dataset import read_dataset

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


# ---- the validation chapter ----------------------------------------------------------------
# From the validation datasets (validation/crosscheck.py writes them) and the base case only.

VALIDATION_FIGURES = {
    "opensees_frequencies": {
        "source": "opensees",
        "title": "Natural frequencies: elastokin against OpenSees",
        "caption": "Relative difference of the first six natural frequencies, for each link "
                   "section: hermite3 against OpenSees at the same mesh (4 elements per link), "
                   "hermite5 at 4 and 16 elements against the Richardson extrapolation of "
                   "OpenSees at 8 and 16 elements, and, for scale, OpenSees' own error at 4 "
                   "elements against its extrapolation. Lines: the largest difference over the "
                   "poses; dots: each pose; dashed: the tolerance of the comparison of the same "
                   "colour. Differences below 1e-16 are drawn at 1e-16.",
    },
    "opensees_transient": {
        "source": "opensees",
        "title": "Step response: elastokin against OpenSees",
        "caption": "Platform translation |Δp| of B under a suddenly applied platform force and "
                   "moment at the home pose, hermite3 at 4 elements per link, 1000 Newmark "
                   "steps of the case's time step from rest with zero initial acceleration, "
                   "undamped and with the case's Rayleigh damping (top; elastokin solid, "
                   "OpenSees dashed: they coincide), and the size of their difference, "
                   "|Δp_elastokin − Δp_OpenSees|, relative to the peak translation (bottom), "
                   "against the tolerance (dashed; differences below 1e-16 drawn at 1e-16).",
    },
    "mesh_convergence": {
        "source": "mesh",
        "title": "Mesh convergence",
        "caption": "Change of the first natural frequency at t = 0, the peak equivalent stress "
                   "and the peak platform displacement error when the mesh is halved, relative "
                   "to the value on the finest mesh, against the element size h (fraction of "
                   "the exposed link). Filled markers: the asymptotic range the order p is "
                   "fitted to (dashed line), open markers: round-off. The peak displacement is "
                   "mesh independent (exact nodal values), its changes are round-off. Each change "
                   "is drawn at the coarser mesh of its pair.",
    },
    "time_step_convergence": {
        "source": "time_step",
        "title": "Time-step convergence",
        "caption": "Largest change of each history of the base case (platform displacement, "
                   "velocity and acceleration errors, largest equivalent stress) when the time "
                   "step is halved, relative to its change at the coarsest step, with the "
                   "observed order p fitted to all halvings; grey: slopes 1 and 2.",
    },
    "energy_balance": {
        "source": "base_case",
        "title": "Energy balance and equation residual of the base case",
        "caption": "The energy terms of the base case along the path (top), the residual of the "
                   "energy balance ΔE − (W_ext − W_diss + W_par) (middle) and the relative "
                   "residual of the equations of motion at every step (bottom, tolerance "
                   "dashed; the first step is the quasi-static start, not an equilibrium of the "
                   "dynamic equation by construction).",
    },
}
"""The validation figures: their dataset (``source``: ``opensees``, ``mesh``, ``time_step`` or
``base_case``), title and caption."""

_FLOOR = 1e-16


def _floor(values):
    values = np.abs(np.asarray(values, float))
    return np.where(values > _FLOOR, values, _FLOOR)


def opensees_frequencies(ds):
    """Relative frequency differences per mode, for each section (columns)."""
    import seaborn as sns

    radii = ds["link_radius"].values
    fig, axes = _new_figure(1, len(radii), (5.2 * len(radii) + 0.8, 4.6), sharey=True)
    f = ds["frequency"]
    rich, os4 = "OpenSees, Richardson 8/16", "OpenSees, 4 el."
    series = [
        ("OpenSees 4 el. vs its extrapolation (its own error)", os4, rich, None),
        ("hermite3 4 el. vs OpenSees 4 el.", "elastokin hermite3, 4 el.", os4, "same_mesh"),
        ("hermite5 4 el. vs OpenSees extrapolated", "elastokin hermite5, 4 el.", rich,
         "richardson_4"),
        ("hermite5 16 el. vs OpenSees extrapolated", "elastokin hermite5, 16 el.", rich,
         "richardson_16"),
    ]
    colors = sns.color_palette(PALETTE, len(series))
    modes = ds["mode"].values
    for j, radius in enumerate(radii):
        ax = axes[0, j]
        for k, (label, model, reference, criterion) in enumerate(series):
            if model not in ds["model"].values:
                continue
            rel = _floor(f.sel(link_radius=radius, model=model)
                         / f.sel(link_radius=radius, model=reference) - 1)   # (pose, mode)
            for row in rel:
                ax.plot(modes, row, ls="none", marker="o", ms=3, alpha=0.45, color=colors[k])
            ax.plot(modes, rel.max(axis=0), color=colors[k], marker="o", lw=1.4, label=label)
            if criterion is not None:
                tol = float(ds["criterion_tolerance"].sel(criterion=criterion))
                ax.axhline(tol, color=colors[k], ls="--", lw=1.0,
                           label=f"tolerance {tol:.0e}")
        ax.set_yscale("log")
        ax.set_xticks(modes)
        ax.set_xlabel("mode number")
        ax.set_title(f"link radius {radius * 1e3:g} mm")
        if j == 0:
            ax.set_ylabel("relative frequency difference |Δf| / f (1)")
    axes[0, -1].legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    return fig


def opensees_transient(ds):
    """Platform translation histories of both programs and their relative difference."""
    import seaborn as sns

    radii = ds["transient_radius"].values
    fig, axes = _new_figure(2, len(radii), (4.8 * len(radii) + 2.6, 6.8), sharex=True)
    t = ds["step_time"].values
    factor_t, shown_t = _scale(t, "s")
    colors = sns.color_palette(PALETTE, ds.sizes["damping"])
    tol = float(ds["criterion_tolerance"].sel(criterion="transient"))
    for j, radius in enumerate(radii):
        ek = ds["transient_elastokin"].sel(transient_radius=radius)
        os = ds["transient_opensees"].sel(transient_radius=radius)
        trans = ["x", "y", "z"]
        mag_ek = np.linalg.norm(ek.sel(component=trans).values, axis=-1)    # (damping, time)
        mag_os = np.linalg.norm(os.sel(component=trans).values, axis=-1)
        diff = np.linalg.norm((ek - os).sel(component=trans).values, axis=-1)
        factor, shown = _scale(mag_ek, "m")
        top, bottom = axes[0, j], axes[1, j]
        for d, damping in enumerate(ds["damping"].values):
            top.plot(t * factor_t, mag_ek[d] * factor, color=colors[d], lw=1.3,
                     label=f"elastokin, {damping}")
            top.plot(t * factor_t, mag_os[d] * factor, color=colors[d], lw=1.3, ls=(0, (3, 3)),
                     alpha=0.9, label=f"OpenSees, {damping}")
            bottom.plot(t * factor_t, _floor(diff[d] / mag_ek[d].max()), color=colors[d],
                        lw=1.0, label=damping)
        bottom.axhline(tol, color="black", ls="--", lw=1.0, label=f"tolerance {tol:.0e}")
        bottom.set_yscale("log")
        top.set_title(f"link radius {radius * 1e3:g} mm")
        top.set_ylabel(f"platform translation |Δp| ({shown})")
        bottom.set_ylabel("|difference of Δp| / peak |Δp| (1)")
        bottom.set_xlabel(f"time after the load is applied ({shown_t})")
    axes[0, -1].legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    axes[1, -1].legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    return fig


def mesh_convergence(ds):
    """Relative change on halving the mesh vs element size, per element, with fitted orders."""
    import seaborn as sns

    panels = (("first_frequency", "first natural frequency at t = 0"),
              ("peak_equivalent_stress", "peak equivalent stress"),
              ("peak_displacement_error", "peak displacement error"))
    fig, axes = _new_figure(1, len(panels), (14, 4.6))
    counts = ds["elements_per_link"].values.astype(float)
    h = 1.0 / counts
    colors = sns.color_palette(PALETTE, ds.sizes["element"])
    for ax, (name, label) in zip(axes[0], panels):
        for k, element in enumerate(ds["element"].values):
            q = ds[name].sel(element=element).values
            change = _floor(np.diff(q) / q[-1])
            p = float(ds[f"{name}_fitted_order"].sel(element=element))
            n = int(ds[f"{name}_fitted_pairs"].sel(element=element))
            text = (f"{element}: p = {p:.2f}" if np.isfinite(p)
                    else f"{element}: round-off, no order")
            ax.plot(h[:-1], change, color=colors[k], lw=1.0, label=text)
            ax.plot(h[:n], change[:n], ls="none", marker="o", color=colors[k])
            ax.plot(h[n:-1], change[n:], ls="none", marker="o", mfc="white", color=colors[k])
            if np.isfinite(p):
                fit = np.polyfit(np.log(h[:n]), np.log(change[:n]), 1)
                ax.plot(h[:n], np.exp(np.polyval(fit, np.log(h[:n]))), color=colors[k],
                        ls="--", lw=1.0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("element size h / exposed link length (1)")
        ax.set_ylabel(f"relative change of the {label} (1)")
        ax.legend(loc="best", fontsize="small")
    return fig


def time_step_convergence(ds):
    """Change of each history on halving the step, relative to its first change, vs dt."""
    import seaborn as sns

    names = (("displacement_error", "displacement error"), ("velocity_error", "velocity error"),
             ("acceleration_error", "acceleration error"),
             ("equivalent_stress", "equivalent stress"))
    fig, axes = _new_figure(1, 1, (8, 5))
    ax = axes[0, 0]
    dt = ds["time_step"].values
    factor, shown = _scale(dt, "s")
    colors = sns.color_palette(PALETTE, len(names))
    for k, (name, label) in enumerate(names):
        change = ds[f"{name}_change"].values[:-1]
        p = float(ds[f"{name}_order"])
        ax.plot(dt[:-1] * factor, _floor(change / change[0]), color=colors[k], marker="o",
                label=f"{label} history: p = {p:.2f}")
    for slope, ls in ((1, ":"), (2, "--")):
        ax.plot(dt[:-1] * factor, (dt[:-1] / dt[0]) ** slope, color="grey", ls=ls, lw=1.0,
                label=f"slope {slope}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"time step dt ({shown})")
    ax.set_ylabel("change on halving dt / change at the coarsest dt (1)")
    ax.legend(loc="best", fontsize="small")
    return fig


def energy_balance(ds, tolerance: float = 1e-10):
    """Energy terms, energy residual and equation residual of a case along its path."""
    import seaborn as sns

    terms = {"kinetic_energy": "kinetic energy ½ u̇ᵀMu̇", "strain_energy": "strain energy ½ uᵀKu",
             "external_work": "work of the loads Q", "dissipated_energy": "dissipated (Rayleigh)",
             "parametric_work": "work of the change of M, K along the path"}
    fig, axes = _new_figure(3, 1, (9, 8.5), sharex=True)
    t = ds["time"].values
    colors = sns.color_palette(PALETTE, len(terms))
    top, middle, bottom = axes[:, 0]
    factor, shown = _scale(np.concatenate([ds[n].values for n in terms]), "J")
    for k, (name, label) in enumerate(terms.items()):
        top.plot(t, ds[name].values * factor, color=colors[k], lw=1.2, label=label)
    top.set_ylabel(f"energy ({shown})")
    top.legend(loc="best", fontsize="small", ncol=2)
    residual = ds["energy_residual"].values
    factor, shown = _scale(residual, "J")
    middle.plot(t, residual * factor, color="black", lw=1.0,
                label=f"relative to the largest energy term: max "
                      f"{ds.attrs.get('relative_energy_residual', float('nan')):.1e}")
    middle.set_ylabel(f"energy residual ({shown})")
    middle.legend(loc="best", fontsize="small")
    eq = ds["equation_residual"].values
    bottom.plot(t[1:], _floor(eq[1:]), color=colors[0], lw=0.8, label="steps ≥ 1")
    bottom.plot(t[:1], _floor(eq[:1]), ls="none", marker="s", color=colors[3],
                label="step 0: quasi-static start (not checked)")
    bottom.axhline(tolerance, color="black", ls="--", lw=1.0, label=f"tolerance {tolerance:.0e}")
    bottom.set_yscale("log")
    bottom.set_ylabel("equation residual (1)")
    bottom.set_xlabel(f"time ({ds['time'].attrs.get('units', 's')})")
    bottom.legend(loc="center right", fontsize="small")
    return fig


VALIDATION_KINDS = {"opensees_frequencies": opensees_frequencies,
                    "opensees_transient": opensees_transient,
                    "mesh_convergence": mesh_convergence,
                    "time_step_convergence": time_step_convergence,
                    "energy_balance": energy_balance}


def _check_validation_figure(name: str) -> None:
    if name not in VALIDATION_KINDS:
        raise ValueError(f"validation figure: expected one of {', '.join(VALIDATION_KINDS)}, "
                         f"got {name!r}")


def draw_validation_figure(name: str, dataset, png, svg=None, dpi: int = 150, **options):
    """Draw validation figure ``name`` (:data:`VALIDATION_FIGURES`) from its dataset (or path)
    into ``png`` (and ``svg``); ``options`` go to the drawing function (``tolerance`` of
    ``energy_balance``). Returns the paths written."""
    from .dataset import read_dataset

    _check_validation_figure(name)
    (axes_style, context) = _style()
    import matplotlib.pyplot as plt

    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    with axes_style, context:
        fig = VALIDATION_KINDS[name](ds, **options)
        fig.suptitle(VALIDATION_FIGURES[name]["title"], fontsize="large")
        paths = _save(fig, png, svg, dpi)
    plt.close(fig)
    return paths


def draw_validation_figures(names, datasets: dict, pngs, svgs=None, dpi: int = 150,
                            **options) -> list[Path]:
    """Draw several validation figures, each from the dataset of its ``source``
    (:data:`VALIDATION_FIGURES`): ``datasets`` maps the sources to datasets or paths, each read
    once; ``options`` go to the drawing functions that take them (``tolerance`` of
    ``energy_balance``). Returns the paths written."""
    from .dataset import read_dataset

    names = list(names)
    for name in names:
        _check_validation_figure(name)
    sources = {VALIDATION_FIGURES[n]["source"] for n in names}
    missing = sorted(sources - set(datasets))
    if missing:
        raise ValueError(f"validation figures {', '.join(names)}: expected datasets for the "
                         f"sources {', '.join(sorted(sources))}, got none for {missing[0]!r}")
    read = {source: read_dataset(d) if isinstance(d, (str, os.PathLike)) else d
            for source, d in datasets.items() if source in sources}
    paths = []
    for k, name in enumerate(names):
        taken = {key: value for key, value in options.items()
                 if name in _VALIDATION_OPTIONS.get(key, ())}
        paths += draw_validation_figure(name, read[VALIDATION_FIGURES[name]["source"]], pngs[k],
                                        None if svgs is None else svgs[k], dpi, **taken)
    return paths


_VALIDATION_OPTIONS = {"tolerance": ("energy_balance",)}
"""The figures each option of :func:`draw_validation_figures` is for."""
