"""Adapter of the figure rules: draw the figures of one sweep (PNG and SVG) from its sweep
dataset and indicator table."""

from elastokin.io.log import logged
from elastokin.present.figures import draw_figures

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_figures(smk.params.figures, smk.input.sweep, smk.input.table, smk.output.png,
                 smk.output.svg)
