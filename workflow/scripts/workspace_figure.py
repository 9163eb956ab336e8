"""Adapter of rule figures_workspace: the workspace map's figure (PNG and SVG)."""

from elastokin.io.log import logged
from elastokin.present.workspace_figures import draw_workspace

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    draw_workspace(smk.input.map, smk.output.png, smk.output.svg, base_case=smk.input.base_case)
