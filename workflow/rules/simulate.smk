# One case = one job: kinematics, Newmark integration, stresses and modes in one process.


rule simulate_case:
    output:
        "results/cases/{case}.nc",
    log:
        "results/logs/cases/{case}.log",
    threads: 1
    resources:
        runtime=20,
        mem_mb=1500,
    params:
        # the full case settings and the solver's source digest: a change to either reruns it
        settings=lambda wildcards: STUDY.case_settings(wildcards.case),
        source=SOURCE["solver"],
    script:
        "../scripts/simulate_case.py"
