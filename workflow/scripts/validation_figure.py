"""Adapter of rule validation_figure: draw one validation figure (PNG and SVG)."""

from elastokin.dataset import read_dataset
from elastokin.plotting import draw_validation_figure
from elastokin.study import logged

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    options = {}
    if hasattr(smk.input, "balances"):
        options["tolerance"] = read_dataset(smk.input.balances).attrs["equation_tolerance"]
    draw_validation_figure(smk.wildcards.vfigure, smk.input.dataset, smk.output.png,
                           smk.output.svg, **options)
