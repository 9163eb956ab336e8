"""The figures of the report's validation chapter, from the validation datasets
(:mod:`elastokin.validation`) and the base case's dataset only."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..io.netcdf import read_dataset
from .style import new_figure, palette, save, scaled, theme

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
    radii = ds["link_radius"].values
    fig, axes = new_figure(1, len(radii), (5.2 * len(radii) + 0.8, 4.6), sharey=True)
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
    colors = palette(len(series))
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
    radii = ds["transient_radius"].values
    fig, axes = new_figure(2, len(radii), (4.8 * len(radii) + 2.6, 6.8), sharex=True)
    t = ds["step_time"].values
    factor_t, shown_t = scaled(t, "s")
    colors = palette(ds.sizes["damping"])
    tol = float(ds["criterion_tolerance"].sel(criterion="transient"))
    for j, radius in enumerate(radii):
        ek = ds["transient_elastokin"].sel(transient_radius=radius)
        os = ds["transient_opensees"].sel(transient_radius=radius)
        trans = ["x", "y", "z"]
        mag_ek = np.linalg.norm(ek.sel(component=trans).values, axis=-1)    # (damping, time)
        mag_os = np.linalg.norm(os.sel(component=trans).values, axis=-1)
        diff = np.linalg.norm((ek - os).sel(component=trans).values, axis=-1)
        factor, shown = scaled(mag_ek, "m")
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
    panels = (("first_frequency", "first natural frequency at t = 0"),
              ("peak_equivalent_stress", "peak equivalent stress"),
              ("peak_displacement_error", "peak displacement error"))
    fig, axes = new_figure(1, len(panels), (14, 4.6))
    counts = ds["elements_per_link"].values.astype(float)
    h = 1.0 / counts
    colors = palette(ds.sizes["element"])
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
    names = (("displacement_error", "displacement error"), ("velocity_error", "velocity error"),
             ("acceleration_error", "acceleration error"),
             ("equivalent_stress", "equivalent stress"))
    fig, axes = new_figure(1, 1, (8, 5))
    ax = axes[0, 0]
    dt = ds["time_step"].values
    factor, shown = scaled(dt, "s")
    colors = palette(len(names))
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


def equation_tolerances(balances):
    """The tolerance of each case's equation residual in a balances dataset, over ``case``:
    its own, which grows with its Newmark amplification κ_N (``equation_tolerance``); in a
    dataset written before the tolerance was per case, the one floor of all cases."""
    if "equation_tolerance" in balances:
        return balances["equation_tolerance"]
    import xarray as xr

    return xr.DataArray(np.full(balances.sizes["case"], balances.attrs["equation_tolerance"]),
                        coords={"case": balances["case"]}, dims="case")


def energy_balance(ds, tolerance: float = 1e-10):
    """Energy terms, energy residual and equation residual of a case along its path."""
    terms = {"kinetic_energy": "kinetic energy ½ u̇ᵀMu̇", "strain_energy": "strain energy ½ uᵀKu",
             "external_work": "work of the loads Q", "dissipated_energy": "dissipated (Rayleigh)",
             "parametric_work": "work of the change of M, K along the path"}
    fig, axes = new_figure(3, 1, (9, 8.5), sharex=True)
    t = ds["time"].values
    colors = palette(len(terms))
    top, middle, bottom = axes[:, 0]
    factor, shown = scaled(np.concatenate([ds[n].values for n in terms]), "J")
    for k, (name, label) in enumerate(terms.items()):
        top.plot(t, ds[name].values * factor, color=colors[k], lw=1.2, label=label)
    top.set_ylabel(f"energy ({shown})")
    top.legend(loc="best", fontsize="small", ncol=2)
    residual = ds["energy_residual"].values
    factor, shown = scaled(residual, "J")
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
    _check_validation_figure(name)
    import matplotlib.pyplot as plt

    ds = read_dataset(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    with theme():
        fig = VALIDATION_KINDS[name](ds, **options)
        fig.suptitle(VALIDATION_FIGURES[name]["title"], fontsize="large")
        paths = save(fig, png, svg, dpi)
    plt.close(fig)
    return paths


def draw_validation_figures(names, datasets: dict, pngs, svgs=None, dpi: int = 150,
                            **options) -> list[Path]:
    """Draw several validation figures, each from the dataset of its ``source``
    (:data:`VALIDATION_FIGURES`): ``datasets`` maps the sources to datasets or paths, each read
    once; ``options`` go to the drawing functions that take them (``tolerance`` of
    ``energy_balance``). Returns the paths written."""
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
