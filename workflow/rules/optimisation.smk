# Design optimisation (the study's `optimisation`): the genetic algorithm's designs, each a case
# of the whole path, in one job (its generations follow one another); the chosen design as a full
# case; their figure.


if STUDY.optimisation is not None:

    rule optimise:
        output:
            dataset="results/optimisation/designs.nc",
            chosen="results/optimisation/chosen.yaml",
        log:
            "results/logs/optimise.log",
        priority: WHOLE_MACHINE_PRIORITY
        threads: 2
        params:
            spec=optimisation_spec_as_dict(STUDY.optimisation),
            settings=STUDY.base_settings,
            # the designs follow from the solver and from the search (study.optimisation)
            source=[SOURCE["solver"], SOURCE["study"]],
        script:
            "../scripts/optimise.py"

    rule optimum_case:
        input:
            "results/optimisation/chosen.yaml",
        output:
            "results/optimisation/optimum.nc",
        log:
            "results/logs/optimum_case.log",
        threads: 1
        params:
            spec=optimisation_spec_as_dict(STUDY.optimisation),
            settings=STUDY.base_settings,
            source=[SOURCE["solver"], SOURCE["study"]],
        script:
            "../scripts/optimum_case.py"

    rule figures_optimisation:
        input:
            designs="results/optimisation/designs.nc",
            optimum="results/optimisation/optimum.nc",
            base_case=case_path(ek.BASE),
        output:
            png=report(
                "results/figures/optimisation.png",
                caption="../report/figures.rst",
                category="Figures",
                labels={"figure": "optimisation"},
            ),
            svg="results/figures/optimisation.svg",
        log:
            "results/logs/figures/optimisation.log",
        group:
            AGGREGATION
        threads: 1
        params:
            captions={"optimisation": rst_text(OPTIMISATION_CAPTION)},
            source=SOURCE["plotting"],
        script:
            "../scripts/optimisation_figure.py"
