"""The report's section on the robot and its lowest modes: the mode-shape figure and, from the
base case's modes dataset (:func:`elastokin.solve.shapes.modes_dataset`), its frequencies,
modal masses, platform shares and the amplitude each shape is drawn at."""

from __future__ import annotations

import os

from ...io.netcdf import read_dataset
from ..robot import display_amplitude
from .tables import png_data_uri

#: The modes the figure and the section show.
SHOWN_MODES = (1, 2, 3)


def modes_context(modes: dict | None) -> dict | None:
    """The section's data (``modes``: ``{"dataset": path or Dataset, "figure": PNG path}``),
    or None without it."""
    if not modes:
        return None
    ds = modes["dataset"]
    ds = read_dataset(ds) if isinstance(ds, (str, os.PathLike)) else ds
    first = ds.isel(modal_time=0)
    rows = [{"mode": int(m), "frequency": f"{float(first['natural_frequency'].sel(mode=m)):.1f}",
             "modal_mass": f"{float(first['modal_mass'].sel(mode=m)):.2f}",
             "platform_share": f"{100 * float(first['platform_share'].sel(mode=m)):.0f}",
             "largest_limb": str(first["link_share"].sel(mode=m).idxmax("limb").values)}
            for m in SHOWN_MODES if m in ds["mode"].values]
    return {"time": f"{float(ds['modal_time'].values[0]):g}",
            "amplitude_mm": f"{display_amplitude(ds) * 1e3:g}",
            "n_dof": int(ds.attrs.get("n_dof", 0)), "rows": rows,
            "figure": png_data_uri(modes["figure"]) if modes.get("figure") else None}
