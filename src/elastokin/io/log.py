"""Logging: the package's logger, the phases of a computation, and a workflow job's log.

The library never prints: it logs to the logger ``elastokin`` (INFO: the phases of a case and
of a study; DEBUG: more detail), which has no handler of its own, so that an application
decides what to show; the command line shows INFO on a terminal and warnings otherwise
(``-q``, ``-v`` change that), and a workflow job writes INFO into its log.
"""

from __future__ import annotations

import contextlib
import logging
import sys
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
    """Send stdout, stderr and the package's INFO log to ``path`` (a job's log).

    An elastokin error (bad input: the message says what to change) is written there and to
    the job's own stderr as one line ``elastokin: error: …``, and the job exits with status 1
    (``SystemExit``), so that the workflow shows that line and not a traceback of the job's
    script. Any other error is written with its traceback and re-raised."""
    if path is None:
        yield
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    line = None
    with open(path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        handler = logging.StreamHandler(log)
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
        level = logger.level
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        try:
            yield
        except ElastokinError as exc:
            line = f"elastokin: error: {exc}"
            print(line, file=log)
        except BaseException:
            traceback.print_exc(file=log)
            raise
        finally:
            logger.removeHandler(handler)
            logger.setLevel(level)
    if line is not None:
        print(line, file=sys.stderr)         # the job's stderr again, outside the redirection
        raise SystemExit(1)
