"""A workflow job's log: its output and, on failure, one line or the traceback."""

from __future__ import annotations

import contextlib
import traceback
from pathlib import Path

from ..errors import ElastokinError


@contextlib.contextmanager
def logged(path: str | Path | None):
    """Send stdout and stderr to ``path`` (a job's log); an elastokin error is written there as
    one line ``elastokin: error: …`` before it is re-raised, any other error with its traceback."""
    if path is None:
        yield
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            yield
        except ElastokinError as exc:
            print(f"elastokin: error: {exc}", file=log)
            raise
        except BaseException:
            traceback.print_exc(file=log)
            raise
