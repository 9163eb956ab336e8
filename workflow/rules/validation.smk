# The report's validation chapter: elastokin against OpenSeesPy at fixed poses
# (frequencies, statics, matrices, a transient), the mesh and time-step convergence studies and
# the energy and equation balances of every case, each with its tolerance and verdict
# (elastokin.validation), and their figures (elastokin.present.validation_figures). The sizes of the studies
# are the study's `report.validation` (config/README.md).
VALIDATION = STUDY.report.get("validation") or {}
# The fixed-pose and convergence studies need no case. At VALIDATION_PRIORITY (common.smk),
# after the cases and sweeps but before the figures, they and their figures fill the cores
# around the cases instead of waiting at the end of the study with the report; the balances
# and the energy balance figure, short, go before the figures.
VALIDATION_DATA = {
    "opensees": "results/validation/opensees.nc",
    "mesh": "results/validation/mesh_convergence.nc",
    "time_step": "results/validation/time_step_convergence.nc",
    "balances": "results/validation/balances.nc",
}
VALIDATION_TARGETS = [
    *VALIDATION_DATA.values(),
    *expand(
        "results/validation/{name}.{ext}", name=VALIDATION_FIGURES, ext=("png", "svg")
    ),
]


rule validation_opensees:
    output:
        VALIDATION_DATA["opensees"],
    log:
        "results/logs/validation/opensees.log",
    # the longest of the fixed studies (its figure job waits for it): first among them
    priority: VALIDATION_PRIORITY + 1
    threads: 1
    params:
        settings=STUDY.base_settings,
        opensees=VALIDATION.get("opensees") or {},
        source=SOURCE["validation"],
    script:
        "../scripts/validation_opensees.py"


rule validation_mesh:
    output:
        VALIDATION_DATA["mesh"],
    log:
        "results/logs/validation/mesh_convergence.log",
    priority: VALIDATION_PRIORITY
    threads: 1
    params:
        study="mesh",
        settings=STUDY.base_settings,
        sizes=VALIDATION.get("element_counts"),
        source=SOURCE["validation"],
    script:
        "../scripts/validation_convergence.py"


rule validation_time_step:
    output:
        VALIDATION_DATA["time_step"],
    log:
        "results/logs/validation/time_step_convergence.log",
    priority: VALIDATION_PRIORITY
    threads: 1
    params:
        study="time_step",
        settings=STUDY.base_settings,
        sizes=VALIDATION.get("time_steps"),
        source=SOURCE["validation"],
    script:
        "../scripts/validation_convergence.py"


rule validation_balances:
    input:
        # the balance figures of every case are in the chunks' summaries, one file a chunk
        summary_paths(STUDY.cases),
    output:
        VALIDATION_DATA["balances"],
    log:
        "results/logs/validation/balances.log",
    priority: VALIDATION_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        cases=list(STUDY.cases),
        source=SOURCE["validation"],
    script:
        "../scripts/validation_balances.py"


# The validation figures in two jobs: those of the fixed-pose and convergence studies, ready
# early, and the energy balance of the base case, which waits for the balances of all cases.
VALIDATION_FIGURE_JOBS = {
    "studies": [n for n, f in VALIDATION_FIGURES.items() if f["source"] != "base_case"],
    "base_case": [
        n for n, f in VALIDATION_FIGURES.items() if f["source"] == "base_case"
    ],
}

for job_name, names in VALIDATION_FIGURE_JOBS.items():

    rule:
        name:
            f"validation_figures_{job_name}"
        input:
            **validation_figure_inputs(names),
        output:
            png=[
                report(
                    f"results/validation/{name}.png",
                    caption="../report/figures.rst",
                    category="Validation",
                    labels={"figure": name},
                )
                for name in names
            ],
            svg=[f"results/validation/{name}.svg" for name in names],
        log:
            f"results/logs/validation/figures/{job_name}.log",
        priority: VALIDATION_PRIORITY
        group:
            AGGREGATION
        threads: 1
        params:
            figures=names,
            captions={n: rst_text(VALIDATION_FIGURES[n]["caption"]) for n in names},
            source=SOURCE["plotting"],
        script:
            "../scripts/validation_figures.py"
