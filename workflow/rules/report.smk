# The report: one template rendered to a self-contained HTML file and to PDF (WeasyPrint), with
# its validation chapter from the validation targets (validation.smk), and the chapters that need
# no case as the study's report.chapters asks (chapter(), common.smk).


rule report:
    input:
        base_case=case_path(ek.BASE),
        indicators="results/tables/indicators.csv",
        claims="results/tables/claims.json",
        readings="results/tables/claims_by_reading.json",
        figures=expand("results/figures/{figure}.png", figure=STUDY.figures),
        validation_opensees=chapter("validation", VALIDATION_DATA["opensees"]),
        validation_mesh=chapter("validation", VALIDATION_DATA["mesh"]),
        validation_time_step=chapter("validation", VALIDATION_DATA["time_step"]),
        validation_balances=chapter("validation", VALIDATION_DATA["balances"]),
        validation_figures=chapter(
            "validation",
            *expand("results/validation/{name}.png", name=VALIDATION_FIGURES),
        ),
        sensitivity=SENSITIVITY_TARGETS[:1],
        sensitivity_figure=SENSITIVITY_TARGETS[2:3],
        workspace=WORKSPACE_TARGETS[:1],
        workspace_figure=WORKSPACE_TARGETS[1:2],
        optimisation=OPTIMISATION_TARGETS[:2],
        optimisation_figure=OPTIMISATION_TARGETS[2:3],
        modes=chapter("modes", MODES_DATA),
        modes_figure=chapter("modes", MODES_FIGURE),
        model_variants=chapter("model_variants", MODEL_VARIANTS),
    output:
        html="results/report/report.html",
        pdf="results/report/report.pdf",
    log:
        "results/logs/report.log",
    group:
        AGGREGATION
    threads: 1
    params:
        study=ek.study_meta(STUDY),
        figures=list(STUDY.figures),
        validation_figures=list(VALIDATION_FIGURES),
        source=SOURCE["report"],
        # the stages' source digests, which the report shows, as the workflow computed them
        digests=SOURCE,
    script:
        "../scripts/report.py"
