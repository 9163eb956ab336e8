"""Adapter of the validation figure rules: draw validation figures (PNG and SVG) from their
datasets."""

from elastokin.io.log import logged
from elastokin.io.netcdf import read_dataset
from elastokin.present.validation_figures import draw_validation_figures, equation_tolerances

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    datasets = {source: smk.input[source] for source in
                ("opensees", "mesh", "time_step", "base_case") if hasattr(smk.input, source)}
    options = {}
    if hasattr(smk.input, "balances"):
        # the base case's own tolerance, the one its verdict in the balances table uses
        case = read_dataset(smk.input.base_case, lambda ds: []).attrs["case"]
        tolerances = equation_tolerances(read_dataset(smk.input.balances))
        options["tolerance"] = float(tolerances.sel(case=case))
    draw_validation_figures(smk.params.figures, datasets, smk.output.png, smk.output.svg,
                            **options)
