"""How the cases of a study run: in chunks of several cases a job, storing their full
histories or their indicators only."""

from __future__ import annotations

import math

DEFAULT_EXECUTION = {"chunk_size": "auto", "store": "full", "sweep_histories_max_cases": 25}
"""How the cases run: ``chunk_size`` cases a job (``auto``: :func:`auto_chunk_size`), ``store``
``full`` histories or ``indicators`` only, and ``sweep_histories_max_cases``: the largest sweep
whose dataset keeps its cases' histories (a 100-case sweep of full histories is 400 MB, and
combining and compressing it took 20 s; the schema's defaults)."""


def execution_settings(spec: dict | None) -> dict:
    """The ``execution`` settings of a study with their defaults (the study schema has checked
    the keys, the types and the ranges)."""
    return {**DEFAULT_EXECUTION, **(spec or {})}


def auto_chunk_size(n_cases: int) -> int:
    """The chunk size of ``chunk_size: auto`` for a study of ``n_cases`` cases:
    max(16, ⌈2 √n⌉).

    A chunk pays about 2 s to start (a new process: imports and compiled kernels 1.2 s, then
    the job's own start), the work of four or five reference cases; a changed value reruns
    its whole chunk. Chunks of 2 √n cases keep both costs small as a study grows: 100 cases
    run in 5 chunks, 1,000 in 16 of at most 64, 10,000 in 50 of 200 (enough chunks for a
    cluster of as many cores), and a changed value reruns 2 √n cases of n.
    """
    return max(16, math.ceil(2.0 * math.sqrt(n_cases)))


def chunks_of(sweeps: dict, cases, size: int | str) -> dict[str, tuple[str, ...]]:
    """The cases in chunks of at most ``size`` (``"auto"``: :func:`auto_chunk_size`): the
    cases in the order of the sweeps (each once; the base case last if no sweep has it), cut
    into the fewest chunks of at most ``size``, of equal sizes to within one, named
    ``cases.<k>``. A changed value changes one case in place, so it changes one chunk."""
    ordered = list(dict.fromkeys([*(c for sweep in sweeps.values() for c in sweep.cases),
                                  *cases]))
    if size == "auto":
        size = auto_chunk_size(len(ordered))
    n_chunks = -(-len(ordered) // size)
    base, extra = divmod(len(ordered), n_chunks)
    chunks: dict[str, tuple[str, ...]] = {}
    start = 0
    for k in range(n_chunks):
        stop = start + base + (1 if k < extra else 0)
        chunks[f"cases.{k}"] = tuple(ordered[start:stop])
        start = stop
    return chunks
