"""Adapter of rules validation_mesh and validation_time_step: a convergence study of the base
case with its observed orders and checks."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository (validation/)

from elastokin.dataset import write_dataset
from elastokin.study import logged
from validation import crosscheck

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    if smk.params.study == "mesh":
        counts = smk.params.sizes or crosscheck.DEFAULTS["element_counts"]
        ds = crosscheck.mesh_convergence(smk.params.settings, counts)
    else:
        steps = smk.params.sizes or crosscheck.DEFAULTS["time_steps"]
        ds = crosscheck.time_step_convergence(smk.params.settings, steps)
    write_dataset(ds, smk.output[0])
    for i in range(ds.sizes["check"]):
        print(f"{ds.check_verdict.values[i]:5s} {ds.check_quantity.values[i]} "
              f"{ds.check_element.values[i]}: {ds.check_measure.values[i]} = "
              f"{float(ds.check_value.values[i]):.3g}")
