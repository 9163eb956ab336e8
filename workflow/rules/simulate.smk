# The cases, in chunks: one job computes the cases of one chunk (at most execution.chunk_size
# cases, in the order of the sweeps) in one process, so the imports and the compiled kernels are
# loaded once a chunk. Each case stays a target of its own: asking for it runs its chunk. A
# finished case is also kept in CASE_CACHE under the digest of its settings and the solver's
# code: when a case of a chunk fails, Snakemake removes the chunk's outputs, but a rerun takes
# the finished ones from the cache instead of computing them again. The chunk's summary holds
# the indicators of all its cases in one file (common.smk).
CASE_CACHE = "results/.cache/cases"


for chunk_name, chunk_cases in STUDY.chunks.items():

    rule:
        name:
            f"simulate_{chunk_name}"
        output:
            cases=[case_path(name) for name in chunk_cases],
            summary=summary_path(chunk_name),
        log:
            f"results/logs/cases/{chunk_name}.log",
        priority: CASES_PRIORITY
        threads: 1
        resources:
            runtime=10 + 2 * len(chunk_cases),
            mem_mb=1500,
        params:
            # the full settings of every case and the solver's source digest: a change to
            # either reruns the chunk
            settings=[STUDY.case_settings(name) for name in chunk_cases],
            indicators_only=[STUDY.stores_indicators_only(name) for name in chunk_cases],
            source=SOURCE["solver"],
            cache=CASE_CACHE,
        script:
            "../scripts/simulate_chunk.py"
