# The report: one template rendered to a self-contained HTML file and to PDF (WeasyPrint).


rule report:
    input:
        base_case=case_path(ek.BASE),
        indicators="results/tables/indicators.csv",
        claims="results/tables/claims.json",
        figures=expand("results/figures/{figure}.png", figure=STUDY.figures),
    output:
        html="results/report/report.html",
        pdf="results/report/report.pdf",
    log:
        "results/logs/report.log",
    threads: 1
    params:
        study=ek.study_meta(STUDY),
        figures=list(STUDY.figures),
        source=SOURCE["report"],
    script:
        "../scripts/report.py"
