"""Adapter of rule claims: test the paper's claims on the indicator table."""

from elastokin.study import evaluate_claims, logged, read_table, write_claims

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    results = evaluate_claims(read_table(smk.input[0]), smk.params.sweep_parameters,
                              smk.params.options)
    write_claims(results, smk.output.json, smk.output.csv)
    for r in results:
        print(f"claim {r.claim.number:2d}: {r.verdict}")
