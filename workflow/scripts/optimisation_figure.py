"""Adapter of rule figures_optimisation: the Pareto front and the chosen design (PNG, SVG)."""

from elastokin.io.log import logged
from elastokin.present.optimisation_figures import draw_optimisation

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_optimisation(smk.input.designs, smk.output.png, smk.output.svg,
                      optimum=smk.input.optimum, base_case=smk.input.base_case)
