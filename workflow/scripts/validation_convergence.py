"""Adapter of rules validation_mesh and validation_time_step: a convergence study of the base
case with its observed orders and checks."""

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.validation import convergence

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    if smk.params.study == "mesh":
        counts = smk.params.sizes or convergence.DEFAULTS["element_counts"]
        ds = convergence.mesh_convergence(smk.params.settings, counts)
    else:
        steps = smk.params.sizes or convergence.DEFAULTS["time_steps"]
        ds = convergence.time_step_convergence(smk.params.settings, steps)
    write_dataset(ds, smk.output[0])
    for i in range(ds.sizes["check"]):
        print(f"{ds.check_verdict.values[i]:5s} {ds.check_quantity.values[i]} "
              f"{ds.check_element.values[i]}: {ds.check_measure.values[i]} = "
              f"{float(ds.check_value.values[i]):.3g}")
