"""Logging: the package's logger, the phases of a computation, and a workflow job's log.

The library never prints: it logs to the logger ``elastokin`` (INFO: the phases of a case and
of a study; DEBUG: more detail), which has no handler of its own, so that an application
decides what to show; the command line shows INFO on a terminal and warnings otherwise
(``-q``, ``-v`` change that), and a workflow job writes INFO into its log.
"""

from __future__ import annotations

import contextlib
import logging
import time
import traceback
from pathlib import Path

from ..errors import ElastokinError

logger = logging.getLogger("elastokin")


@contextlib.contextmanager
def phase(name: str, log: logging.Logger = logger):
    """Log ``name`` when it starts (DEBUG) and, with its wall time, when it ends (INFO)."""
    log.debug("%s ...", name)
    start = time.perf_counter()
    yield
    log.info("%s: %.2f s", name, time.perf_counter() - start)


@contextlib.contextmanager
def logged(path: str | Path | None):
    """Send stdout, stderr and the package's INFO log to ``path`` (a job's log); an elastokin
    error is written there as one line ``elastokin: error: …`` before it is re-raised, any other
    error with its traceback."""
    if path is None:
        yield
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        handler = logging.StreamHandler(log)
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
        level = logger.level
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        try:
            yield
        except ElastokinError as exc:
            print(f"elastokin: error: {exc}", file=log)
            raise
        except BaseException:
            traceback.print_exc(file=log)
            raise
        finally:
            logger.removeHandler(handler)
            logger.setLevel(level)
