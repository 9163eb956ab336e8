"""Adapter of rule figures_mode_shapes: the reference geometry and the first three mode shapes
(PNG and SVG) from the modes dataset."""

from elastokin.io.log import logged
from elastokin.present.robot import draw_mode_shapes

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_mode_shapes(smk.input.modes, smk.output.png, smk.output.svg)
