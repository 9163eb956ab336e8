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


SPLIT_FROM = 10
"""The fewest cases that ``chunk_size: auto`` cuts into two chunks rather than one. A chunk's
start costs about five cases (:func:`auto_chunk_size`), so from ten cases two chunks on two
cores end sooner than one. Measured on the paper's 17 cases (without the report's fixed
chapters): in one chunk of 9 s, while the other core waited, the study took 38.8 and 37.9 s;
in two chunks of 6 s, 34.2 and 35.5 s (in turn)."""


def auto_chunk_size(n_cases: int) -> int:
    """The chunk size of ``chunk_size: auto`` for a study of ``n_cases`` cases:
    max(64, ⌈2 √n⌉).

    A chunk pays a fixed cost F to start (a new process: imports, the compiled kernels' first
    call, the job's own start). :func:`chunks_of` makes the number of chunks even and their
    sizes equal to within one, so on two cores the chunks end together and what large chunks
    cost is only the spread of the cases' own times. Measured on the 101-case product sweep:
    in 6 chunks of 16 or 17 (the former max(16, ⌈2 √n⌉)) its cases took 50 core-s, 25 s of a
    53 s study; in 2 chunks 42 core-s, 21 s of 48 s; so F ≈ 2 s, five times a case in a chunk
    (0.38 s), about a tenth of a 64-case chunk. A changed value reruns its chunk, which takes
    its other cases from the case cache (:func:`elastokin.pipeline.run_chunk`). Above 1,024
    cases the size grows as 2 √n, so 10,000 cases run in 50 chunks of 200 (``snakemake -n``
    stays quick); 100 cases run in 2 chunks of 50, 276 in 6 of 46, 1,000 in 16 of at most 63.
    On a cluster with many cores, a smaller ``chunk_size`` keeps more of them busy.
    """
    return max(64, math.ceil(2.0 * math.sqrt(n_cases)))


def chunks_of(sweeps: dict, cases, size: int | str) -> dict[str, tuple[str, ...]]:
    """The cases in chunks of at most ``size`` (``"auto"``: :func:`auto_chunk_size`): the
    cases in the order of the sweeps (each once; the base case last if no sweep has it), cut
    into the fewest chunks of at most ``size`` (with ``"auto"``, an even number of them, two
    from :data:`SPLIT_FROM` cases: two cores end together), of equal sizes to within one,
    named ``cases.<k>``. A changed value changes one case in place, so it changes one
    chunk."""
    ordered = list(dict.fromkeys([*(c for sweep in sweeps.values() for c in sweep.cases),
                                  *cases]))
    auto = size == "auto"
    if auto:
        size = auto_chunk_size(len(ordered))
    n_chunks = -(-len(ordered) // size)
    if auto and (n_chunks > 1 or len(ordered) >= SPLIT_FROM):
        # an even number of chunks: on two cores an odd one ran its last chunk alone (101
        # cases in 5 chunks: 12 s of one idle core in a 50 s study)
        n_chunks = min(n_chunks + n_chunks % 2, len(ordered))
    base, extra = divmod(len(ordered), n_chunks)
    chunks: dict[str, tuple[str, ...]] = {}
    start = 0
    for k in range(n_chunks):
        stop = start + base + (1 if k < extra else 0)
        chunks[f"cases.{k}"] = tuple(ordered[start:stop])
        start = stop
    return chunks


def halves(sizes: list[int]) -> int:
    """Where to cut items of ``sizes`` (in their order) into two parts of the closest sums:
    the first index of the second part (1 … n − 1; n for fewer than two items, all in one)."""
    if len(sizes) < 2:
        return len(sizes)
    total = sum(sizes)
    # the first of the closest cuts: |total − 2 × (sum of the first k)| smallest
    return min(range(1, len(sizes)), key=lambda k: abs(total - 2 * sum(sizes[:k])))
