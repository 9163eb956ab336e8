"""Provenance: the versions that made a result and the digests of the source it depends on.

A workflow rule takes :func:`source_digest` of its stage as a parameter, so that a change to the
code reruns exactly the results that code made. The digests follow the package's import graph
(:mod:`elastokin.imports`): a stage's digest covers the modules of its folders and every module
they import, with the data files of their folders, so a change in ``present/`` redraws the
figures and the report only, a change in ``study/`` reruns the tables and the claims, and a change
in ``model/``, ``fe/`` or ``solve/`` reruns the cases.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from importlib import metadata
from pathlib import Path

from . import imports
from ._version import __version__
from .io.atomic import atomic_write

STAGES = {
    "solver": ("model", "fe", "solve"),
    "study": ("study",),
    "plotting": ("present/figures.py", "present/validation_figures.py",
                 "present/sensitivity_figures.py", "present/workspace_figures.py",
                 "present/robot.py"),
    "report": ("present/report",),
    "validation": ("validation",),
}
"""The folders (or modules) of each stage of the workflow, relative to the package."""

DATA_SUFFIXES = (".yaml", ".json", ".j2", ".html", ".css")
"""The files besides modules that count as source: data, schemas, templates."""


def _package_dir(path: Path, root: Path) -> Path:
    """The folder of the package that a data file belongs to: the nearest folder above it with
    an ``__init__.py`` (``model/data/materials.yaml`` belongs to ``model/``)."""
    for folder in path.parents:
        if (folder / "__init__.py").exists() or folder == root:
            return folder
    return root


def _source_tree(root: Path) -> tuple[dict[str, set[str]], dict[str, Path], dict[Path, Path]]:
    """What the stage digests are read from, found once: the package's import graph, its
    modules by name, and its data files with the package folder each belongs to."""
    data = {path: _package_dir(path, root) for path in root.rglob("*")
            if path.is_file() and path.suffix in DATA_SUFFIXES and "__pycache__" not in path.parts}
    known = imports.modules(root)
    return kept_import_graph(root, known), known, data


GRAPH_CACHE = "elastokin-import-graph.json"
"""The file in the package's ``__pycache__`` that keeps its import graph (:func:`kept_import_graph`)."""


def kept_import_graph(root: Path = imports.ROOT, known: dict[str, Path] | None = None
                      ) -> dict[str, set[str]]:
    """:func:`elastokin.imports.import_graph` of the package at ``root``, kept in its
    ``__pycache__`` (:data:`GRAPH_CACHE`) under a digest of every module's name and source:
    reading the modules' syntax trees takes 0.3 s, and the workflow asks for the digests each
    time it starts, and each job on a cluster. A changed, added or removed module changes the
    digest, so the graph is read from the source again; an unreadable or unwritable cache is
    the same as none."""
    root = Path(root)
    known = imports.modules(root) if known is None else known
    h = hashlib.sha256()
    for name, path in known.items():
        h.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    key, cache = h.hexdigest(), root / "__pycache__" / GRAPH_CACHE
    try:
        kept = json.loads(cache.read_text(encoding="utf-8"))
        if kept["key"] == key:
            return {name: set(deps) for name, deps in kept["graph"].items()}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass
    graph = {name: imports.imports_of(name, known) for name in known}
    text = json.dumps({"key": key, "graph": {n: sorted(d) for n, d in graph.items()}})
    try:
        atomic_write(cache, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    except OSError:
        pass
    return graph


def _stage_files(part: str, root: Path, tree) -> list[Path]:
    graph, known, data = tree
    start = set()
    for entry in STAGES[part]:
        target = root / entry
        start |= {name for name, path in known.items()
                  if path == target or target in path.parents}
    files = {known[name] for name in imports.closure(start, graph)}
    packages = {path.parent for path in files}
    files |= {path for path, package in data.items() if package in packages}
    return sorted(files)


def _checked(parts) -> tuple[str, ...]:
    parts = tuple(parts)
    for part in parts:
        if part not in STAGES:
            raise ValueError(f"part: expected one of {', '.join(STAGES)}, got {part!r}")
    return parts


def source_files(part: str = "solver", root: Path = imports.ROOT) -> list[Path]:
    """The package's source files that stage ``part`` depends on: the modules of its folders,
    every module of the package they import (transitively) and the data of those folders.

    ``root`` is the package's source folder (another copy of it, in the tests)."""
    (part,) = _checked([part])
    root = Path(root)
    return _stage_files(part, root, _source_tree(root))


def source_digests(parts=tuple(STAGES), root: Path = imports.ROOT) -> dict[str, str]:
    """:func:`source_digest` of each stage of ``parts`` (default: all), from one reading of
    the package's import graph (:func:`kept_import_graph`; the workflow asks for every stage
    each time it starts)."""
    parts, root = _checked(parts), Path(root)
    tree = _source_tree(root)
    out = {}
    for part in parts:
        h = hashlib.sha256()
        for path in _stage_files(part, root, tree):
            h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
        out[part] = h.hexdigest()
    return out


def source_digest(part: str = "solver", root: Path = imports.ROOT) -> str:
    """SHA-256 of :func:`source_files` of stage ``part`` (paths and contents).

    ``solver``: what computes a case (``model/``, ``fe/``, ``solve/``); ``study``: the sweeps,
    indicators and claims; ``plotting``: the figures; ``report``: the report;
    ``validation``: the cross-checks. Workflow rules take it as a parameter, so that a change to
    the code reruns the results it made, and only those.
    """
    return source_digests([part], root)[part]


_WARM_PREFIX = "elastokin-kernels-"


def kernels_warm_marker(solver_digest: str, settings: dict) -> Path | None:
    """The empty file that says the solver's compiled kernels are in numba's cache for cases
    like ``settings`` (plain data: a case's settings), as the solver of ``solver_digest``
    compiled them under this Python and numba; None where it cannot be kept.

    The workflow loads every kernel once before its jobs start, so that jobs starting together
    do not each compile them (about 18 s on a cold cache); that costs 1.3 s even when the
    cache is warm. The marker lets it skip the load: it lives with numba's cache
    (``NUMBA_CACHE_DIR``, else the package's own ``__pycache__``), so clearing that clears it
    too, and it is named by the digests, so a change of the solver's code or of the base case
    asks for the load again. A stale marker (a cache cleared elsewhere) only makes the first
    jobs compile for themselves. None where that folder cannot be written (a read-only
    install without ``NUMBA_CACHE_DIR``): the kernels are then loaded every time.
    """
    folder = Path(os.environ.get("NUMBA_CACHE_DIR") or imports.ROOT / "__pycache__")
    if not os.access(folder if folder.is_dir() else folder.parent, os.W_OK):
        return None
    tools = f"py{sys.version_info[0]}{sys.version_info[1]}-numba{installed_version('numba')}"
    return folder / f"{_WARM_PREFIX}{solver_digest[:16]}-{data_digest(settings)[:16]}-{tools}"


def mark_kernels_warm(marker: Path) -> None:
    """Create ``marker`` (:func:`kernels_warm_marker`) and remove the markers of other
    versions of the solver's code, left by earlier edits (only a return to that exact code
    would match one again, and it then loads the kernels once more); a folder that refuses the
    file is left as it is (the kernels are then loaded again next time)."""
    solver = marker.name[len(_WARM_PREFIX):].split("-")[0]
    try:
        marker.parent.mkdir(parents=True, exist_ok=True)
        for old in marker.parent.glob(f"{_WARM_PREFIX}*"):
            if not old.name.startswith(f"{_WARM_PREFIX}{solver}-"):
                old.unlink(missing_ok=True)
        marker.touch()
    except OSError:
        pass


def data_digest(data) -> str:
    """SHA-256 (hex) of plain data (settings, a configuration) as canonical JSON: sorted keys,
    no spaces, anything else as its ``str``."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def installed_version(dist: str) -> str:
    """The installed version of the distribution ``dist``; ``"unknown"`` where it is not
    installed."""
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "unknown"


def versions() -> dict[str, str]:
    """Versions of elastokin, Python and the libraries that made the results (those
    installed)."""
    out = {"elastokin": __version__, "python": sys.version.split()[0]}
    for dist in ("numpy", "scipy", "xarray", "netCDF4", "pandas", "matplotlib", "seaborn",
                 "jinja2", "weasyprint", "snakemake", "joblib", "pyyaml", "jsonschema"):
        if (version := installed_version(dist)) != "unknown":
            out[dist] = version
    return out
