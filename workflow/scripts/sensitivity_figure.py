"""Adapter of rule figures_sensitivity: the Sobol indices' figure (PNG and SVG)."""

from elastokin.io.log import logged
from elastokin.present.sensitivity_figures import draw_sensitivity

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_sensitivity(smk.input[0], smk.output.png, smk.output.svg)
