# Sweeps: the cases of each sweep concatenated along its parameters and their trend indicators
# (one job per sweep: dataset and table), then the study's table and the paper's claims tested
# on them.


rule sweep:
    input:
        sweep_cases,
    output:
        dataset="results/sweeps/{sweep}.nc",
        indicators="results/tables/indicators/{sweep}.csv",
    log:
        "results/logs/sweeps/{sweep}.log",
    threads: 1
    params:
        sweep=lambda wildcards: STUDY.sweep(wildcards.sweep).as_dict(),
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
    threads: 1
    params:
        sweep_parameters=STUDY.sweep_parameters(),
        options=STUDY.claim_options,
        readings={name: r.as_dict() for name, r in STUDY.readings.items()},
        source=SOURCE["study"],
    script:
        "../scripts/claims.py"
