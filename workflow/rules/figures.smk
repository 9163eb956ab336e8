# Figures: one job each, from the sweep dataset and the sweep's indicator table only.


rule figure:
    input:
        unpack(figure_inputs),
    output:
        png=report(
            "results/figures/{figure}.png",
            caption="../report/figure.rst",
            category="Figures",
            labels={"figure": "{figure}"},
        ),
        svg="results/figures/{figure}.svg",
    log:
        "results/logs/figures/{figure}.log",
    threads: 1
    params:
        figure=lambda wildcards: STUDY.figure(wildcards.figure).as_dict(),
        caption=lambda wildcards: STUDY.figure(wildcards.figure).caption,
        source=SOURCE["plotting"],
    script:
        "../scripts/figure.py"
