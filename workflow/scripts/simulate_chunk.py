"""Adapter of the simulate rules: simulate the cases of one chunk into their datasets (each
also kept in the case cache, so a failing case never costs the others their results) and the
chunk's summary of their indicators."""

from elastokin.io.log import logged
from elastokin.pipeline import run_chunk

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    run_chunk(smk.params.settings, list(smk.output.cases), smk.params.indicators_only,
              cache=smk.params.cache, summary=smk.output.summary,
              solver_digest=smk.params.source)
