"""Adapter of rule claims: test the paper's claims on the indicator table."""

from elastokin.io.log import logged
from elastokin.io.tables import read_table
from elastokin.study.claims import evaluate_claims, write_claims

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    results = evaluate_claims(read_table(smk.input[0]), smk.params.sweep_parameters,
                              smk.params.options)
    write_claims(results, smk.output.json, smk.output.csv)
    for r in results:
        print(f"claim {r.claim.number:2d}: {r.verdict}")
