# The workspace map (the study's `workspace_map`): the structure analysed pose by pose over a
# grid of platform positions, without time integration, and its figure with the study's path.


if STUDY.workspace is not None:

    rule workspace_map:
        output:
            "results/workspace/map.nc",
        log:
            "results/logs/workspace_map.log",
        priority: WHOLE_MACHINE_PRIORITY
        threads: 2
        params:
            settings=STUDY.base_settings,
            grid=STUDY.workspace,
            source=SOURCE["solver"],
        script:
            "../scripts/workspace_map.py"

    rule figures_workspace:
        input:
            map="results/workspace/map.nc",
            base_case=case_path(ek.BASE),
        output:
            png=report(
                "results/figures/workspace_map.png",
                caption="../report/figures.rst",
                category="Figures",
                labels={"figure": "workspace_map"},
            ),
            svg="results/figures/workspace_map.svg",
        log:
            "results/logs/figures/workspace_map.log",
        group:
            AGGREGATION
        threads: 1
        params:
            captions={"workspace_map": rst_text(WORKSPACE_CAPTION)},
            source=SOURCE["plotting"],
        script:
            "../scripts/workspace_figure.py"
