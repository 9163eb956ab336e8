"""Adapter of rule sensitivity: the Sobol indices of the sample's cases (their indicators from the
chunks' summaries), and their ranking."""

import pandas as pd

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.io.summaries import read_summaries
from elastokin.io.tables import write_table
from elastokin.pipeline import sensitivity_outputs
from elastokin.study.sensitivity import analyze, ranking, sample, spec_from_dict

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    spec = spec_from_dict(smk.params.spec)
    cases = read_summaries(smk.input)         # the indicators of the sample's cases, by name
    outputs = sensitivity_outputs([cases[name] for name in smk.params.cases], spec)
    ds = analyze(spec, sample(spec), outputs)
    write_dataset(ds, smk.output.dataset)
    rows = [{"output": entry["output"], "rank": k + 1, **p}
            for entry in ranking(ds) for k, p in enumerate(entry["parameters"])]
    write_table(pd.DataFrame(rows), smk.output.ranking)
    for entry in ranking(ds):
        top = entry["parameters"][0]
        print(f"{entry['output']}: {top['parameter']} (ST = {top['total']:.2f} ± "
              f"{top['total_confidence']:.2f})")
