"""Tables (CSV) as the workflow writes and reads them: atomically, with empty limbs kept empty."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .atomic import atomic_write


def read_table(path):
    """Read an indicator table (CSV) written by the workflow."""
    table = pd.read_csv(path, keep_default_na=False, na_values=[""],
                        dtype={"limb": str, "case": str, "sweep": str})
    table["limb"] = table["limb"].fillna("")
    return table


def write_table(table, path) -> Path:
    """Write a table to CSV atomically."""
    return atomic_write(path, lambda tmp: table.to_csv(tmp, index=False, na_rep=""))
