# Sweeps: the cases of each sweep concatenated along its parameters, their trend indicators
# (one table per sweep, then one for the study) and the paper's claims tested on them.


rule combine_sweep:
    input:
        sweep_cases,
    output:
        "results/sweeps/{sweep}.nc",
    log:
        "results/logs/sweeps/{sweep}.log",
    threads: 1
    params:
        sweep=lambda wildcards: STUDY.sweep(wildcards.sweep).as_dict(),
        source=SOURCE["study"],
    script:
        "../scripts/combine_sweep.py"


rule sweep_indicators:
    input:
        "results/sweeps/{sweep}.nc",
    output:
        "results/tables/indicators/{sweep}.csv",
    log:
        "results/logs/indicators/{sweep}.log",
    threads: 1
    params:
        source=SOURCE["study"],
    script:
        "../scripts/sweep_indicators.py"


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
    log:
        "results/logs/claims.log",
    threads: 1
    params:
        sweep_parameters=STUDY.sweep_parameters(),
        options=STUDY.claim_options,
        source=SOURCE["study"],
    script:
        "../scripts/claims.py"
