"""Adapter of rule validation_balances: energy and equation residuals of every case."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository (validation/)

from elastokin.dataset import write_dataset
from elastokin.study import logged
from validation import crosscheck

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    ds = crosscheck.balance_summary(list(smk.input), smk.params.cases)
    write_dataset(ds, smk.output[0])
    print(f"{ds.sizes['case']} cases: relative energy residual <= "
          f"{float(ds.relative_energy_residual.max()):.2e}, equation residual (steps >= 1) <= "
          f"{float(ds.max_equation_residual.max()):.2e}")
