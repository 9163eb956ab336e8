"""Adapter of rule validation_balances: energy and equation residuals of every case, from the
chunks' summaries."""

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.io.summaries import read_summaries
from elastokin.validation.convergence import balance_summary

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    cases = read_summaries(smk.input)         # the indicators of every case, by name
    ds = balance_summary([cases[name] for name in smk.params.cases], smk.params.cases)
    write_dataset(ds, smk.output[0])
    print(f"{ds.sizes['case']} cases: relative energy residual <= "
          f"{float(ds.relative_energy_residual.max()):.2e}, equation residual (steps >= 1) <= "
          f"{float(ds.max_equation_residual.max()):.2e}")
