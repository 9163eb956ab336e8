# Figures: one job per sweep draws all of that sweep's figures (matplotlib and seaborn start
# once, not once per figure), from the sweep dataset and the sweep's indicator table only. Each
# figure stays a target of its own: asking for one runs its sweep's job.


for sweep_name in STUDY.sweeps:
    names = STUDY.sweep_figures(sweep_name)
    if not names:
        continue

    rule:
        name:
            f"figures_{sweep_name}"
        input:
            sweep=f"results/sweeps/{sweep_name}.nc",
            table=f"results/tables/indicators/{sweep_name}.csv",
        output:
            png=[
                report(
                    path,
                    caption="../report/figures.rst",
                    category="Figures",
                    labels={"figure": name},
                )
                for name, path in zip(names, figure_paths(names, "png"))
            ],
            svg=figure_paths(names, "svg"),
        log:
            f"results/logs/figures/{sweep_name}.log",
        group:
            AGGREGATION
        threads: 1
        params:
            figures=[STUDY.figure(name).as_dict() for name in names],
            captions=figure_captions(names),
            source=SOURCE["plotting"],
        script:
            "../scripts/figures.py"
