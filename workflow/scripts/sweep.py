"""Adapter of the sweep rules: concatenate each sweep's case datasets along its parameters and
write the dataset and its trend indicators, for every sweep of the job. A sweep of indicators
takes its cases' datasets from the chunks' summaries, the others from the case files."""

from pathlib import Path

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.io.summaries import read_summaries
from elastokin.io.tables import write_table
from elastokin.study.indicators import indicator_table
from elastokin.study.spec import Sweep
from elastokin.study.sweeps import combine_sweep

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    files = {Path(path).stem: path for path in smk.input.cases}
    summaries = read_summaries(smk.input.summaries)
    for spec, of_indicators, dataset, indicators in zip(
            smk.params.sweeps, smk.params.of_indicators, smk.output.datasets,
            smk.output.indicators):
        sweep = Sweep.from_dict(spec)
        cases = summaries if of_indicators else files
        ds = combine_sweep([cases[c] for c in sweep.cases], sweep,
                           smk.params.histories_max_cases)
        write_dataset(ds, dataset)
        print(f"sweep {sweep.name!r}: {len(sweep.cases)} cases, dims {dict(ds.sizes)}")
        table = indicator_table(ds, sweep.name)
        write_table(table, indicators)
        print(f"{len(table)} indicator rows")
