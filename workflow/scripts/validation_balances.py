"""Adapter of rule validation_balances: energy and equation residuals of every case."""

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.validation.convergence import balance_summary

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    ds = balance_summary(list(smk.input), smk.params.cases)
    write_dataset(ds, smk.output[0])
    print(f"{ds.sizes['case']} cases: relative energy residual <= "
          f"{float(ds.relative_energy_residual.max()):.2e}, equation residual (steps >= 1) <= "
          f"{float(ds.max_equation_residual.max()):.2e}")
