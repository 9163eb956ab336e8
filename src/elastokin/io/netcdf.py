"""netCDF files of the datasets: CF-1.10, compressed, written atomically, read fully into memory.

Every file the project writes follows the CF conventions (checked by
``tests/test_cf_compliance.py``): the global attributes of :func:`global_attributes`, udunits
units, no fill value on coordinates, numeric arrays of :data:`COMPRESS_FROM` bytes or more
compressed (zlib level 1 with shuffle, which makes a case file about a third smaller), except
where the writer asks for none: a case file by default (case key ``output.compression``),
because deflate is most of the time it takes to write one. Every numeric array carries HDF5's
Fletcher-32 checksum, which the library checks on every read: a file damaged after it was
written fails to read (:class:`~elastokin.errors.InputFileError`) instead of giving other
numbers. Zeroing 64 bytes at each of 137 places of an uncompressed case file, 87 gave other
numbers silently without it, 2 with it (measured; the rest failed to read or hit no data). It
costs a full case file (5,000 steps) about 6 ms of its 39 ms write and 4 ms of its 33 ms read,
16 ms of the 109 ms of a compressed write (medians of 12 and 6, in turn), and 1.7 % of its
size; an indicators-only case grows by a third (35 to 47 kB), its small arrays then needing
chunk indexes.

A time of the motion (a variable with ``standard_name: time``) is a duration in s in memory. CF
identifies a time coordinate by a reference date in its units, and the motion has no date: on
disk it is counted from the arbitrary epoch :data:`TIME_EPOCH` (the value is the same number of
seconds), and :func:`read_dataset` gives it back in s. Read these files with
:func:`read_dataset`; plain ``xarray.open_dataset`` would show such times as dates in 1970.
"""

from __future__ import annotations

import os
from datetime import datetime, timezone
from pathlib import Path

import xarray as xr

from .._version import __version__
from ..errors import InputFileError
from .atomic import atomic_write

CONVENTIONS = "CF-1.10"
"""The metadata conventions of every dataset written."""

REFERENCES = (
    "Chen, Liang, Deng and Wang, Elastokinetics modeling and characteristic analysis of the "
    "parallel robot mechanism, Journal of Vibroengineering, article 1822 (the model and the "
    "study); the equations as computed: docs/model.md of elastokin")
"""The global ``references`` attribute: the source paper and the model's documentation."""

TIME_EPOCH = "1970-01-01 00:00:00"
"""The reference date of the times of the motion on disk (arbitrary: the motion has no date)."""

_TIME_UNITS = f"s since {TIME_EPOCH}"
# level 1: a case file of 5,000 steps takes 96 ms to write at level 1 and 114 ms at level 4,
# and its size differs by 1 % (2.91 MB against 2.88 MB; uncompressed 4.19 MB, written in
# 20 ms); the filters netCDF-C builds without plugins: deflate and shuffle
_COMPRESSION = {"zlib": True, "complevel": 1, "shuffle": True}
COMPRESSIONS = ("none", "zlib")
"""The ways :func:`write_dataset` stores arrays."""
COMPRESS_FROM = 4096
"""Arrays of at least this many bytes are compressed; a smaller one would gain less than its
chunk index costs (an indicators-only case grew by a third with all arrays compressed)."""


def global_attributes(title: str, history: str) -> dict:
    """The CF global attributes of a dataset made now: ``title``, ``Conventions``, ``source``,
    ``history`` (one line: when, the package version, ``history``), ``references`` and
    ``created`` (ISO 8601, UTC)."""
    created = datetime.now(timezone.utc).isoformat(timespec="seconds")
    return {"title": title, "Conventions": CONVENTIONS, "source": f"elastokin {__version__}",
            "history": f"{created} elastokin {__version__}: {history}",
            "references": REFERENCES, "created": created}


def _cf_encoded(ds: xr.Dataset, compression: str = "zlib") -> tuple[xr.Dataset, dict]:
    """``ds`` as it goes to disk, with the encoding of each variable."""
    out = ds.copy(deep=False)
    if "Conventions" not in out.attrs:
        # a dataset built without them (a validation study, say) still gets a CF header
        out.attrs = {**global_attributes(out.attrs.get("title", "elastokin dataset"),
                                         "written"), **out.attrs}
    encoding = {}
    for name, var in out.variables.items():
        # the file's layout is decided here, not inherited from the files a dataset was read from
        var.encoding = {}
        enc = {}
        if var.ndim and var.dtype.kind in "fiu":
            enc["fletcher32"] = True          # a damaged chunk fails to read, never misreads
            if compression == "zlib" and var.nbytes >= COMPRESS_FROM:
                enc.update(_COMPRESSION)
        if name in out.coords and var.dtype.kind == "f":
            enc["_FillValue"] = None          # CF: a coordinate has no missing values
        if var.attrs.get("standard_name") == "time" and var.attrs.get("units") == "s":
            var.attrs = {**var.attrs, "units": _TIME_UNITS, "calendar": "proleptic_gregorian"}
        encoding[name] = enc
    return out, encoding


def write_dataset(ds: xr.Dataset, path: str | os.PathLike, compression: str = "zlib") -> Path:
    """Write ``ds`` to netCDF at ``path`` atomically (a crash never leaves a partial file there),
    CF-1.10, its arrays compressed (``compression="zlib"``, see the module's docstring) or not
    (``"none"``)."""
    if compression not in COMPRESSIONS:
        raise ValueError(f"compression: expected one of {COMPRESSIONS}, got {compression!r}")
    out, encoding = _cf_encoded(ds, compression)
    return atomic_write(path, lambda tmp: out.to_netcdf(tmp, engine="netcdf4",
                                                        encoding=encoding))


def read_dataset(path: str | os.PathLike, variables=None, group: str | None = None) -> xr.Dataset:
    """Read a dataset fully into memory (the file is closed on return); the times of the motion
    in s, as they were written.

    ``variables``, if given, is called with the unread dataset and returns the names of the
    variables to read (with their coordinates and the global attributes); the others are not
    read from the file. ``group``: the netCDF group to read (the root by default).

    Raises
    ------
    InputFileError
        The file does not exist or is not a readable netCDF file (truncated, damaged, or
        another format).
    """
    if not os.path.isfile(path):
        raise InputFileError(f"{os.fspath(path)}: expected a netCDF dataset, but " + (
            "it is not a regular file" if os.path.exists(path) else "the file does not exist"))
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_times=False, group=group) as ds:
            if variables is not None:
                ds = ds[[name for name in variables(ds) if name in ds.data_vars]]
            ds = ds.load()
    except (OSError, RuntimeError, AttributeError) as exc:
        # netCDF4 reports a truncated or damaged file as an OSError (NetCDF: HDF error), and
        # damaged attributes as an AttributeError (NetCDF: Can't open HDF5 attribute)
        if isinstance(exc, AttributeError) and not str(exc).startswith("NetCDF:"):
            raise
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        if group is not None and str(exc.args[0] if exc.args else "").startswith("group not"):
            raise InputFileError(f"{os.fspath(path)}: expected a netCDF group {group!r}, but "
                                 "the file has none") from None
        raise InputFileError(f"{os.fspath(path)}: expected a readable netCDF dataset, got an "
                             f"unreadable file ({reason}); delete it to have it computed "
                             "again") from None
    for var in ds.variables.values():
        if var.attrs.get("units") == _TIME_UNITS:
            var.attrs = {k: v for k, v in var.attrs.items() if k != "calendar"} | {"units": "s"}
    return ds
