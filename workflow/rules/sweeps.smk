# Sweeps: the cases of each sweep concatenated along its parameters and their trend indicators
# (a dataset and a table a sweep; one job for the sweeps of each reading, since a job's start
# costs more than a small sweep, and two for the study's own, one for each core), then the
# study's table and the paper's claims tested on them.


for group_name, group_sweeps in STUDY.sweep_groups.items():

    rule:
        name:
            f"sweeps_{group_name}"
        input:
            # a sweep of indicators (a large one) reads the chunks' summaries, one file a
            # chunk; one that keeps its cases' histories reads their datasets
            cases=list(
                dict.fromkeys(
                    case_path(case)
                    for sweep in group_sweeps
                    if not STUDY.sweep_of_indicators(sweep)
                    for case in STUDY.sweep(sweep).cases
                )
            ),
            summaries=summary_paths(
                case
                for sweep in group_sweeps
                if STUDY.sweep_of_indicators(sweep)
                for case in STUDY.sweep(sweep).cases
            ),
        output:
            datasets=[f"results/sweeps/{sweep}.nc" for sweep in group_sweeps],
            indicators=[
                f"results/tables/indicators/{sweep}.csv" for sweep in group_sweeps
            ],
        log:
            f"results/logs/sweeps/{group_name}.log",
        priority: SWEEPS_PRIORITY
        group:
            AGGREGATION
        threads: 1
        params:
            sweeps=[STUDY.sweep(sweep).as_dict() for sweep in group_sweeps],
            of_indicators=[STUDY.sweep_of_indicators(sweep) for sweep in group_sweeps],
            histories_max_cases=STUDY.execution["sweep_histories_max_cases"],
            source=SOURCE["study"],
        script:
            "../scripts/sweep.py"


rule indicator_table:
    input:
        expand("results/tables/indicators/{sweep}.csv", sweep=STUDY.sweeps),
    output:
        "results/tables/indicators.csv",
    log:
        "results/logs/indicators.log",
    priority: SWEEPS_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        source=SOURCE["study"],
    script:
        "../scripts/indicator_table.py"


rule claims:
    input:
        "results/tables/indicators.csv",
    output:
        json="results/tables/claims.json",
        csv="results/tables/claims.csv",
        readings_json="results/tables/claims_by_reading.json",
        readings_csv="results/tables/claims_by_reading.csv",
    log:
        "results/logs/claims.log",
    priority: SWEEPS_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        sweep_parameters=STUDY.sweep_parameters(),
        options=STUDY.claim_options,
        readings={name: r.as_dict() for name, r in STUDY.readings.items()},
        source=SOURCE["study"],
    script:
        "../scripts/claims.py"
