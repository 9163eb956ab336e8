"""Trend indicators: a sweep dataset reduced to a long table, one row per case and indicator.

Indicators: ``mean``, ``max`` and ``rms`` over time of each error's translational magnitude;
``mean`` and ``max`` of each limb's largest equivalent stress; ``mean``, ``min`` and ``max`` of the
first natural frequency over the modal instants; the vibrating share of the velocity and
acceleration errors (:func:`dynamic_share`).
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import xarray as xr

from ..io.netcdf import global_attributes
from ..quantities import ERROR_QUANTITIES
from .spec import BASE, CASE_PROPERTIES

INDICATOR_COLUMNS = ("sweep", "case", "quantity", "statistic", "limb", "value", "units")


def indicator_table(ds, sweep_name: str | None = None):
    """Trend indicators of a sweep dataset, one row per case, indicator (and limb).

    Indicators: ``mean``, ``max`` and ``rms`` over time of each error's translational magnitude
    (``displacement_error``, ``velocity_error``, ``acceleration_error``); ``mean`` and ``max``
    over time of each limb's largest ``equivalent_stress`` along its link; ``mean``, ``min`` and
    ``max`` over the modal instants of the ``first_natural_frequency``.

    Returns
    -------
    pandas.DataFrame
        Columns ``sweep, case, <one per sweep parameter>, quantity, statistic, limb, value,
        units``; ``limb`` is empty for quantities of the whole mechanism.
    """
    sweep_name = sweep_name or ds.attrs.get("sweep", "")
    keys = json.loads(ds.attrs.get("sweep_parameters", "{}"))
    reductions = (stored_reductions(ds) if ds.attrs.get("store") == "indicators"
                  else history_reductions(ds))

    # one row per case: its name, its parameter values and its properties
    dims = [d for d in keys if d in ds.dims]
    grid = xr.Dataset(coords={d: ds[d] for d in dims})
    columns = {"case": ds["case"] if "case" in ds.coords else xr.DataArray(BASE)}
    columns.update({c: ds[c] for c in keys if c not in dims})
    columns.update({c: ds[c] for c in CASE_PROPERTIES if c in ds.coords and c not in keys})
    columns = {c: v.reset_coords(drop=True).broadcast_like(grid).values for c, v in columns.items()}
    lookup = []
    for idx in np.ndindex(*(ds.sizes[d] for d in dims)):
        row = {d: ds[d].values[i].item() for d, i in zip(dims, idx)}
        row.update({c: v[idx].item() for c, v in columns.items()})
        lookup.append(row)
    lookup = pd.DataFrame(lookup)

    frames = []
    for quantity, statistic, da in ((q, st, d) for q, st, d, _ in reductions):
        da = da.drop_vars([c for c in da.coords if c not in da.dims])
        df = (da.to_dataframe(name="value").reset_index() if da.ndim
              else pd.DataFrame({"value": [float(da)]}))
        df = df.merge(lookup, on=dims) if dims else df.assign(**lookup.iloc[0].to_dict())
        if "limb" not in df.columns:
            df["limb"] = ""
        df["quantity"], df["statistic"], df["sweep"] = quantity, statistic, sweep_name
        df["units"] = next(u for q, st, _, u in reductions if q == quantity and st == statistic)
        frames.append(df)
    table = pd.concat(frames, ignore_index=True)
    table["limb"] = table["limb"].astype(str)
    props = [c for c in CASE_PROPERTIES if c in table.columns and c not in keys]
    return table[["sweep", "case", *keys, "quantity", "statistic", "limb", "value", "units",
                  *props]]


def history_reductions(ds) -> list[tuple[str, str, xr.DataArray, str]]:
    """The indicators of a dataset of full histories (a case, or a sweep of cases):
    ``(quantity, statistic, values over the sweep's dimensions (and limb), units)``."""
    reductions = []
    for quantity in ERROR_QUANTITIES:
        m = ds[f"{quantity}_magnitude"]
        units = m.attrs.get("units", "")
        reductions += [(quantity, "mean", m.mean("time"), units),
                       (quantity, "max", m.max("time"), units),
                       (quantity, "rms", np.sqrt((m ** 2).mean("time")), units)]
    s = ds["max_equivalent_stress"]
    reductions += [("equivalent_stress", "mean", s.mean("time"), "Pa"),
                   ("equivalent_stress", "max", s.max("time"), "Pa")]
    f1 = ds["natural_frequency"].sel(mode=1, drop=True)
    reductions += [("first_natural_frequency", stat, getattr(f1, stat)("modal_time"), "Hz")
                   for stat in ("mean", "min", "max")]
    shares = dynamic_share(ds)
    if shares is not None:
        reductions += [("velocity_error", "dynamic_share", shares[0], "1"),
                       ("acceleration_error", "dynamic_share", shares[1], "1")]
    return reductions


_STATISTIC_TEXT = {"mean": "mean over the trajectory of", "max": "maximum over the trajectory of",
                   "rms": "RMS over the trajectory of", "min": "minimum over the trajectory of",
                   "dynamic_share": "vibrating share of"}

_QUANTITY_TEXT = {"displacement_error": "the platform's translational displacement error",
                  "velocity_error": "the platform's translational velocity error",
                  "acceleration_error": "the platform's translational acceleration error",
                  "equivalent_stress": "the largest equivalent stress along the link",
                  "first_natural_frequency": "the first natural frequency"}


def indicator_variable(quantity: str, statistic: str) -> str:
    """The name of an indicator's variable in a dataset of indicators only."""
    return f"{quantity}__{statistic}"


def indicator_sources(ds) -> list[str]:
    """The variables of a case dataset that :func:`case_indicators` reads (all of a dataset of
    indicators only): for :func:`elastokin.io.netcdf.read_dataset`, which then leaves the
    rest, the stresses at every station among them, unread."""
    if ds.attrs.get("store") == "indicators":
        return list(ds.data_vars)
    return ["natural_frequency", "max_equivalent_stress", "equation_residual",
            *ERROR_QUANTITIES, *(f"{q}_magnitude" for q in ERROR_QUANTITIES)]


def case_indicators(ds: xr.Dataset) -> xr.Dataset:
    """The dataset of one case reduced to its trend indicators (``store: indicators``).

    It keeps the case's attributes (its configuration), the natural frequencies along the path
    (small, and drawn in the frequency figures), each indicator of
    :func:`history_reductions` as a variable ``<quantity>__<statistic>`` with units and long
    name, and the balance figures of the validation chapter as attributes; ``store`` says it
    holds indicators only. :func:`indicator_table` gives the same rows from it as from the full
    dataset.
    """
    line = global_attributes(ds.attrs.get("title", ""), "reduced to its trend indicators")
    history = "\n".join(h for h in (ds.attrs.get("history", ""), line["history"]) if h)
    variables = {"natural_frequency": ds["natural_frequency"]}
    for quantity, statistic, da, units in history_reductions(ds):
        da = da.drop_vars([c for c in da.coords if c not in da.dims])
        variables[indicator_variable(quantity, statistic)] = da.assign_attrs(
            units=units, long_name=f"{_STATISTIC_TEXT[statistic]} {_QUANTITY_TEXT[quantity]}",
            quantity=quantity, statistic=statistic)
    # built at once: one assignment a variable aligned the dataset anew each time (26 ms a case)
    out = xr.Dataset(variables, attrs={**ds.attrs, "history": history, "store": "indicators"})
    er = ds["equation_residual"].values
    time = ds["time"].values
    out.attrs.update({
        "first_step_equation_residual": float(er[0]),
        "max_equation_residual_after_start": float(er[1:].max()) if er.size > 1 else np.nan,
        "time_step_s": float(time[1] - time[0]) if time.size > 1 else np.nan,
        "n_steps": int(time.size - 1),
    })
    return out


def stored_reductions(ds) -> list[tuple[str, str, xr.DataArray, str]]:
    """The indicators of a dataset of indicators only, in the order they were stored (that of
    :func:`history_reductions`)."""
    return [(da.attrs["quantity"], da.attrs["statistic"], da, da.attrs.get("units", ""))
            for da in ds.data_vars.values() if "quantity" in da.attrs and "statistic" in da.attrs]


def dynamic_share(ds, trim: float = 0.05):
    """The vibrating share of the velocity and acceleration errors of each case.

    A case's displacement error is low-pass filtered at a quarter of its lowest first natural
    frequency (4th-order Butterworth, forwards and backwards) and differentiated: that is the
    quasi-static part, the slow change of the sag with the pose. The share is
    mean |error − quasi-static part| / mean |error| (translational magnitudes), away from the
    first and last ``trim`` of the trajectory: 0 for a purely quasi-static response, about 1 or
    more for vibration.

    Returns
    -------
    (xarray.DataArray, xarray.DataArray) or None
        The shares of the velocity and of the acceleration error, over the sweep's dimensions;
        None when the time step cannot resolve the cut-off frequency.
    """
    # imported here: its kernel loads numba, which the jobs that only read indicators skip
    from .lowpass import butter_lowpass_sos, filtfilt

    t = ds["time"].values
    n = len(t)
    dt = float(t[1] - t[0]) if n > 1 else 0.0
    if n < 40:
        return None
    keep = slice(int(trim * n), n - int(trim * n))
    sweep_dims = [d for d in ds["natural_frequency"].dims if d not in ("modal_time", "mode")]
    f1 = ds["natural_frequency"].sel(mode=1).min("modal_time")
    errors = {q: ds[q].transpose(*sweep_dims, "time", "axis").values for q in ERROR_QUANTITIES}
    shape = tuple(ds.sizes[d] for d in sweep_dims)
    shares = np.full((2, *shape), np.nan)
    for idx in np.ndindex(*shape):
        cutoff = float(f1.values[idx]) / 4
        if not cutoff < 0.25 / dt:
            return None
        # second-order sections: at the cut-offs of slender links (Wn ~ 1e-5) the transfer
        # function's coefficients lose every digit (b ~ Wn⁴) and its initial state can be
        # exactly singular
        sos = butter_lowpass_sos(4, cutoff * 2 * dt)
        quasi_v = np.gradient(filtfilt(sos, errors["displacement_error"][idx]), dt, axis=0)
        quasi = (quasi_v, np.gradient(quasi_v, dt, axis=0))
        for k, q in enumerate(("velocity_error", "acceleration_error")):
            e = errors[q][idx]
            den = np.linalg.norm(e, axis=-1)[keep].mean()
            if den > 0:
                shares[(k, *idx)] = np.linalg.norm(e - quasi[k], axis=-1)[keep].mean() / den
    coords = {d: ds[d] for d in sweep_dims if d in ds.coords}
    return tuple(xr.DataArray(shares[k], dims=sweep_dims, coords=coords, attrs={"units": "1"})
                 for k in range(2))


def select(table, sweep: str | None, quantity: str, statistic: str, limb: str = ""):
    """Rows of ``table`` for one indicator of one sweep (``sweep=None``: the base case)."""
    t = table
    if sweep is None:
        t = t[t["case"] == BASE].drop_duplicates(["quantity", "statistic", "limb"])
    else:
        t = t[t["sweep"] == sweep]
    t = t[(t["quantity"] == quantity) & (t["statistic"] == statistic)]
    if limb != "*":
        t = t[t["limb"].fillna("").astype(str) == str(limb)]
    return t
