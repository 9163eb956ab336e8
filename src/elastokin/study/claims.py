"""Claims evaluated into verdicts, and written for the report (JSON) and for readers (CSV).

A claim is ``reproduced`` when every check passes, ``not reproduced`` when one fails (with the
physical reason derived from the measurements), ``not tested`` when the study lacks the sweep a
check needs.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..io.atomic import atomic_write
from ..io.tables import write_table
from .checks import ClaimResult, evaluate_check
from .paper import PAPER_CLAIMS
from .spec import DEFAULT_CLAIM_OPTIONS


def evaluate_claims(table, sweep_parameters: dict[str, dict[str, str]],
                    options: dict | None = None, claims=None) -> list[ClaimResult]:
    """Test each claim against the indicator table.

    Parameters
    ----------
    table
        The indicator table (:func:`indicator_table` of every sweep, concatenated).
    sweep_parameters
        ``{sweep: {dimension: dotted key}}``; a check finds its sweep by the keys it varies.
    options
        Thresholds, :data:`DEFAULT_CLAIM_OPTIONS` by default.
    claims
        The claims, :data:`PAPER_CLAIMS` by default.

    Returns
    -------
    list of ClaimResult
        ``reproduced`` when every check passes, ``not reproduced`` when one fails (with the
        physical reason derived from the measurements), ``not tested`` when the study lacks the
        sweep a check needs.
    """
    options = {**DEFAULT_CLAIM_OPTIONS, **(options or {})}
    results = []
    for claim in PAPER_CLAIMS if claims is None else claims:
        checks = tuple(evaluate_check(c, table, sweep_parameters, options) for c in claim.checks)
        if any(c.passed is False for c in checks):
            verdict = "not reproduced"
        elif any(c.passed is None for c in checks):
            verdict = "not tested"
        else:
            verdict = "reproduced"
        reason = ""
        if verdict == "not reproduced" and claim.reason is not None:
            try:
                reason = claim.reason(table, sweep_parameters, checks)
            except (KeyError, IndexError, ValueError, ZeroDivisionError) as exc:
                reason = f"(the reason could not be derived from this table: {exc})"
        results.append(ClaimResult(claim, verdict, checks, reason))
    return results


def write_claims(results: list[ClaimResult], json_path, csv_path=None) -> Path:
    """Write claim results as JSON (what the report reads) and, optionally, a CSV table."""
    text = json.dumps([r.as_dict() for r in results], indent=1, default=_json_default,
                      ensure_ascii=False)
    path = atomic_write(json_path, lambda tmp: Path(tmp).write_text(text))
    if csv_path is not None:
        write_table(claims_frame(results), csv_path)
    return path


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def claims_frame(results: list[ClaimResult]):
    """The claim results as a table: one row per check."""
    rows = []
    for r in results:
        for c in r.checks:
            rows.append({"claim": r.claim.number, "figure": r.claim.figure,
                         "statement": r.claim.statement, "verdict": r.verdict,
                         "check": c.check.text,
                         "check_passed": "" if c.passed is None else c.passed,
                         "measured": c.measured, "reason": r.reason})
    return pd.DataFrame(rows)

