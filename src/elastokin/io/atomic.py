"""Atomic file writing: a crash or an error never leaves a partial file at the output path."""

from __future__ import annotations

import os
import re
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

from ..errors import OutputPathError


def check_output_path(path, protect=(), option: str = "-o") -> Path:
    """Refuse, before any work, an output path that cannot take a file: empty, an existing
    directory, a device, pipe or socket, one of the files ``protect`` (the inputs), under a
    folder that is missing or not a folder, or in a folder this process cannot write in.
    ``option`` names the command-line option in the message.

    Raises
    ------
    OutputPathError
        One line naming the path and what is wrong with it.
    """
    if path is None or not str(path).strip():
        raise OutputPathError(f"{option}: expected a file path, got {str(path or '')!r}")
    path = Path(path)
    if path.exists():
        mode = path.stat().st_mode
        if stat.S_ISDIR(mode):
            raise OutputPathError(f"{option}: {str(path)!r} is a directory; expected a file path")
        if not stat.S_ISREG(mode):
            raise OutputPathError(f"{option}: {str(path)!r} is not a regular file (a device, a "
                                  "pipe or a socket); expected a file path")
        for other in protect:
            if Path(other).exists() and os.path.samefile(path, other):
                raise OutputPathError(f"{option}: {str(path)!r} is the configuration file itself; "
                                      "expected another file")
    parent = path.parent
    if not parent.exists():
        missing = next(p for p in [parent, *parent.parents] if p.exists())
        if not missing.is_dir():
            raise OutputPathError(f"{option}: {str(missing)!r} is a file, not a folder; expected a "
                                  "path in a folder")
        raise OutputPathError(f"{option}: the folder {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise OutputPathError(f"{option}: {str(parent)!r} is a file, not a folder; expected a "
                              "path in a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".probe", dir=parent)
    except OSError as exc:
        raise OutputPathError(f"{option}: cannot write in the folder {str(parent)!r} "
                              f"({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def _stale_temporaries(path: Path) -> list[Path]:
    """The temporary files an interrupted :func:`atomic_write` of ``path`` left beside it."""
    pattern = re.compile(rf"^\.{re.escape(path.stem)}\.[A-Za-z0-9_]{{8}}{re.escape(path.suffix or '.tmp')}$")
    try:
        return [p for p in path.parent.iterdir() if pattern.match(p.name)]
    except OSError:
        return []


def atomic_write(path: str | os.PathLike, write: Callable[[str], object]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it onto ``path``.

    The temporary file keeps the path's suffix (writers such as matplotlib choose the format from
    it) and gets the mode a plain ``open`` would give; on any error it is removed and whatever
    was at ``path`` before is left untouched. Temporary files of an earlier write of ``path``
    that was killed (so never cleaned up) are removed first.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in _stale_temporaries(path):   # left by a process killed while writing
        stale.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix or ".tmp",
                               dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)              # mkstemp makes the file private; give it the usual mode
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
