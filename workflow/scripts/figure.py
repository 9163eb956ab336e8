"""Adapter of rule figure: draw one figure (PNG and SVG) from its sweep dataset and table."""

from elastokin.plotting import draw_figure
from elastokin.study import logged

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_figure(smk.params.figure, smk.input.sweep, smk.input.table, smk.output.png,
                smk.output.svg)
