"""Adapter of rule report: the HTML and PDF report from the results."""

from elastokin.io.log import logged
from elastokin.present.report.document import write_report

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    figures = dict(zip(smk.params.figures, smk.input.figures))
    validation = None                 # each of these chapters: where report.chapters has it
    if smk.input.validation_opensees:
        validation = {name: smk.input[f"validation_{name}"][0]
                      for name in ("opensees", "mesh", "time_step", "balances")}
        validation["figures"] = dict(zip(smk.params.validation_figures,
                                         smk.input.validation_figures))
    sensitivity = None
    if smk.input.sensitivity:
        sensitivity = {"dataset": smk.input.sensitivity[0],
                       "figure": smk.input.sensitivity_figure[0]}
    workspace = None
    if smk.input.workspace:
        workspace = {"dataset": smk.input.workspace[0], "figure": smk.input.workspace_figure[0]}
    optimisation = None
    if smk.input.optimisation:
        optimisation = {"dataset": smk.input.optimisation[0],
                        "optimum": smk.input.optimisation[1],
                        "figure": smk.input.optimisation_figure[0]}
    modes = None
    if smk.input.modes:
        modes = {"dataset": smk.input.modes[0], "figure": smk.input.modes_figure[0]}
    model_variants = smk.input.model_variants[0] if smk.input.model_variants else None
    write_report(smk.params.study, smk.input.base_case, smk.input.indicators, smk.input.claims,
                 figures, smk.output.html, smk.output.pdf, validation=validation,
                 sensitivity=sensitivity, workspace=workspace,
                 optimisation=optimisation, readings=smk.input.readings, modes=modes,
                 model_variants=model_variants, digests=smk.params.digests)
