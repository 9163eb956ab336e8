"""How the cases of a study run: in chunks of several cases a job, storing their full
histories or their indicators only."""

from __future__ import annotations

DEFAULT_EXECUTION = {"chunk_size": 16, "store": "full", "sweep_histories_max_cases": 25}
"""How the cases run: ``chunk_size`` cases a job, ``store`` ``full`` histories or
``indicators`` only, and ``sweep_histories_max_cases``: the largest sweep whose dataset keeps
its cases' histories (a 100-case sweep of full histories is 400 MB, and combining and
compressing it took 20 s; the schema's defaults)."""


def execution_settings(spec: dict | None) -> dict:
    """The ``execution`` settings of a study with their defaults (the study schema has checked
    the keys, the types and the ranges)."""
    return {**DEFAULT_EXECUTION, **(spec or {})}


def chunks_of(sweeps: dict, cases, size: int) -> dict[str, tuple[str, ...]]:
    """The cases in chunks of at most ``size``: the cases in the order of the sweeps (each
    once; the base case last if no sweep has it), cut into the fewest chunks of at most
    ``size``, of equal sizes to within one, named ``cases.<k>``. A changed value changes one
    case in place, so it changes one chunk."""
    ordered = list(dict.fromkeys([*(c for sweep in sweeps.values() for c in sweep.cases),
                                  *cases]))
    n_chunks = -(-len(ordered) // size)
    base, extra = divmod(len(ordered), n_chunks)
    chunks: dict[str, tuple[str, ...]] = {}
    start = 0
    for k in range(n_chunks):
        stop = start + base + (1 if k < extra else 0)
        chunks[f"cases.{k}"] = tuple(ordered[start:stop])
        start = stop
    return chunks
