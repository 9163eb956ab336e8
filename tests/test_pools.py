"""Worker processes use one BLAS / OpenMP thread each, whatever the environment says (a
workflow job sets OMP_NUM_THREADS to its threads; two workers with two threads each on two
cores ran an optimisation four times slower)."""

import os

from joblib import Parallel, delayed

from elastokin.io.pools import THREAD_VARIABLES, one_thread_per_worker


def _environment(_):
    return {name: os.environ.get(name) for name in THREAD_VARIABLES}


def test_workers_get_one_thread_and_the_environment_is_restored(monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    monkeypatch.delenv("MKL_NUM_THREADS", raising=False)
    with one_thread_per_worker():
        seen = Parallel(n_jobs=2, backend="loky")(delayed(_environment)(k) for k in range(2))
    assert all(env[name] == "1" for env in seen for name in THREAD_VARIABLES)
    assert os.environ["OMP_NUM_THREADS"] == "2" and "MKL_NUM_THREADS" not in os.environ
