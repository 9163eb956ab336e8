# Global sensitivity (the study's `sensitivity`): the Sobol indices of the outputs from the
# indicators of the Saltelli sample's cases (computed by the chunk rules like every case), and
# their figure.


if STUDY.sensitivity is not None:

    rule sensitivity:
        input:
            # the indicators of the sample's cases, in the chunks' summaries
            summary_paths(STUDY.sensitivity_cases),
        output:
            dataset="results/sensitivity/sobol.nc",
            ranking="results/tables/sobol_ranking.csv",
        log:
            "results/logs/sensitivity.log",
        group:
            AGGREGATION
        threads: 1
        params:
            spec=spec_as_dict(STUDY.sensitivity),
            cases=list(STUDY.sensitivity_cases),
            source=SOURCE["study"],
        script:
            "../scripts/sensitivity.py"

    rule figures_sensitivity:
        input:
            "results/sensitivity/sobol.nc",
        output:
            png=report(
                "results/figures/sensitivity.png",
                caption="../report/figures.rst",
                category="Figures",
                labels={"figure": "sensitivity"},
            ),
            svg="results/figures/sensitivity.svg",
        log:
            "results/logs/figures/sensitivity.log",
        group:
            AGGREGATION
        threads: 1
        params:
            captions={"sensitivity": rst_text(SENSITIVITY_CAPTION)},
            source=SOURCE["plotting"],
        script:
            "../scripts/sensitivity_figure.py"
