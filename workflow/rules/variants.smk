# The model-variant table: the base case with each model option beyond the paper switched on
# alone (elastokin.solve.variants.model_variants), for the report's model-variant section.


rule model_variants:
    output:
        MODEL_VARIANTS,
    log:
        "results/logs/model_variants.log",
    priority: FIXED_CHAPTERS_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        settings=STUDY.base_settings,
        source=SOURCE["solver"],
    script:
        "../scripts/model_variants.py"
