"""Process pools: worker processes that each use one BLAS / OpenMP thread.

A case's work is small dense eigenproblems and banded solves, which gain nothing from more
threads, while a study runs one case per core. A workflow job's environment sets
``OMP_NUM_THREADS`` and ``OPENBLAS_NUM_THREADS`` to the job's threads, and joblib's workers
inherit them (its ``inner_max_num_threads`` does not override a value the environment already
sets), so two workers on two cores each ran two threads: measured, an optimisation four times
slower (30.9 s against 7.2 s for two generations).
"""

from __future__ import annotations

import contextlib
import os

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                    "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS",
                    "NUMBA_NUM_THREADS")
"""The variables the thread pools of the numerical libraries read when a process starts."""

POOL_OPTIONS = {"backend": "loky", "inner_max_num_threads": 1}
"""joblib options of the package's process pools (with :func:`one_thread_per_worker`, which
sets what ``inner_max_num_threads`` leaves where the environment has a value)."""


@contextlib.contextmanager
def one_thread_per_worker():
    """Within the block, processes started (joblib's workers) use one thread each; the
    environment is restored afterwards. The running process's own libraries are already
    loaded and keep their threads."""
    saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    os.environ.update({name: "1" for name in THREAD_VARIABLES})
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
