"""Adapter of rule claims: test the paper's claims on the indicator table, under each reading
of the paper (the study's own, as_configured, is claims.json)."""

from elastokin.io.log import logged
from elastokin.io.tables import read_table
from elastokin.study.claims import evaluate_readings, write_claims, write_readings
from elastokin.study.readings import AS_CONFIGURED, Reading

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    readings = {name: Reading(**r) for name, r in smk.params.readings.items()}
    results = evaluate_readings(read_table(smk.input[0]), readings, smk.params.sweep_parameters,
                                smk.params.options)
    write_claims(results[AS_CONFIGURED], smk.output.json, smk.output.csv)
    write_readings(results, smk.output.readings_json, smk.output.readings_csv)
    for r in results[AS_CONFIGURED]:
        others = ", ".join(f"{name} {rs[r.claim.number - 1].verdict}"
                           for name, rs in results.items() if name != AS_CONFIGURED)
        print(f"claim {r.claim.number:2d}: {r.verdict}" + (f" ({others})" if others else ""))
