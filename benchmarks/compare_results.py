"""Compare two results/ trees of the study: are the outputs of a code change the same?

    python benchmarks/compare_results.py OLD_RESULTS NEW_RESULTS

Datasets (``*.nc``) are compared with ``xarray.testing.assert_identical`` after dropping the
attributes that record when (``created``) and with which source a file was made; tables
(CSV, JSON) and figures (PNG, SVG) byte for byte, the SVG files after numbering their clip-path
and marker ids in order of appearance (matplotlib draws them at random unless ``svg.hashsalt``
is set). The report (HTML, PDF) and the logs are left
out: they carry the time of the run and the source digests. Exit status 1 when anything differs.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import xarray as xr

VOLATILE_ATTRS = ("created",)
SKIP = ("logs", "report")


def _strip(ds: xr.Dataset) -> xr.Dataset:
    for name in VOLATILE_ATTRS:
        ds.attrs.pop(name, None)
    return ds


_CLIP_ID = re.compile(rb"\b[mp][0-9a-f]{10}\b")


def _svg(data: bytes) -> bytes:
    ids: dict[bytes, bytes] = {}
    return _CLIP_ID.sub(lambda m: ids.setdefault(m.group(0), b"clip%d" % len(ids)), data)


def compare(old: Path, new: Path) -> list[str]:
    """The relative paths that differ or exist on one side only."""
    def files(root):
        return {p.relative_to(root) for p in root.rglob("*")
                if p.is_file() and p.relative_to(root).parts[0] not in SKIP}

    a, b = files(old), files(new)
    problems = [f"only in {old}: {p}" for p in sorted(a - b)]
    problems += [f"only in {new}: {p}" for p in sorted(b - a)]
    for rel in sorted(a & b):
        if rel.suffix == ".nc":
            with xr.open_dataset(old / rel) as x, xr.open_dataset(new / rel) as y:
                try:
                    xr.testing.assert_identical(_strip(x.load()), _strip(y.load()))
                except AssertionError as exc:
                    problems.append(f"differs: {rel}: {str(exc).splitlines()[0]}")
        elif rel.suffix == ".svg":
            if _svg((old / rel).read_bytes()) != _svg((new / rel).read_bytes()):
                problems.append(f"differs: {rel}")
        elif (old / rel).read_bytes() != (new / rel).read_bytes():
            problems.append(f"differs: {rel}")
    return problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    args = parser.parse_args(argv)
    problems = compare(args.old, args.new)
    n = sum(1 for p in args.old.rglob("*") if p.is_file()
            and p.relative_to(args.old).parts[0] not in SKIP)
    for p in problems:
        print(p)
    print(f"{n} files compared: {'identical' if not problems else f'{len(problems)} differ'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
