"""Claims evaluated into verdicts, and written for the report (JSON) and for readers (CSV).

A claim is ``reproduced`` when every check passes, ``not reproduced`` when one fails (with the
physical reason derived from the measurements), ``not tested`` when the study lacks the sweep a
check needs.
"""

from __future__ import annotations

import json
from dataclasses import replace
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
        verdict = verdict_of(checks)
        reason = ""
        if verdict == "not reproduced" and claim.reason is not None:
            try:
                reason = claim.reason(table, sweep_parameters, checks)
            except (KeyError, IndexError, ValueError, ZeroDivisionError) as exc:
                reason = f"(the reason could not be derived from this table: {exc})"
        results.append(ClaimResult(claim, verdict, checks, reason))
    return results


def verdict_of(checks) -> str:
    """``not reproduced`` when a check fails, else ``not tested`` when one could not be tested,
    else ``undecided`` when one has no verdict (a tie, time steps that disagree), else
    ``reproduced``."""
    if any(c.passed is False for c in checks):
        return "not reproduced"
    if any(c.passed is None and not c.undecided for c in checks):
        return "not tested"
    if any(c.undecided for c in checks):
        return "undecided"
    return "reproduced"


RATE_QUANTITIES = ("acceleration_error",)
"""Indicators that carry the links' vibration: their verdicts need two time steps to agree."""


def converged(result: ClaimResult, half_step: ClaimResult | None) -> ClaimResult:
    """A claim's result at the reading's time step, with each check of a vibration-carrying
    indicator (:data:`RATE_QUANTITIES`) decided only where the result at half the time step
    agrees with it (undecided without that result)."""
    checks = []
    for k, c in enumerate(result.checks):
        if c.check.quantity not in RATE_QUANTITIES or c.passed is None:
            checks.append(c)
            continue
        h = half_step.checks[k] if half_step is not None else None
        if h is None:
            checks.append(replace(c, passed=None, undecided=True,
                                  measured=c.measured + "; time step not checked"))
        elif h.passed == c.passed:
            checks.append(replace(c, measured=c.measured + f"; at half the time step: "
                                  f"{h.measured.split(': ', 1)[-1]} (same verdict)"))
        else:
            checks.append(replace(c, passed=None, undecided=True, measured=(
                c.measured + f"; at half the time step: {h.measured.split(': ', 1)[-1]} — the "
                "verdict changes with the time step, so none is given")))
    verdict = verdict_of(checks)
    return replace(result, checks=tuple(checks), verdict=verdict,
                   reason=result.reason if verdict == "not reproduced" else "")


def evaluate_readings(table, readings: dict, sweep_parameters: dict,
                      options: dict | None = None, claims=None) -> dict[str, list[ClaimResult]]:
    """The claims under each reading (:mod:`elastokin.study.readings`): evaluated on the
    reading's sweeps as if they were the study's, the acceleration checks only where the
    reading's half time step agrees (:func:`converged`)."""
    from .readings import AS_CONFIGURED, reading_sweep_parameters, reading_table

    if not readings:
        return {AS_CONFIGURED: evaluate_claims(table, sweep_parameters, options, claims)}
    out = {}
    for name, reading in readings.items():
        results = evaluate_claims(reading_table(table, reading),
                                  reading_sweep_parameters(reading, sweep_parameters),
                                  options, claims)
        half = [None] * len(results)
        if reading.half_step_sweeps:
            half = evaluate_claims(reading_table(table, reading, half_step=True),
                                   reading_sweep_parameters(reading, sweep_parameters, True),
                                   options, claims)
        out[name] = [converged(r, h) for r, h in zip(results, half)]
    return out


def readings_frame(results: dict[str, list[ClaimResult]]):
    """Claim × reading verdicts, one row per claim, reading and check."""
    rows = []
    for reading, claim_results in results.items():
        for r in claim_results:
            for c in r.checks:
                rows.append({"reading": reading, "claim": r.claim.number, "verdict": r.verdict,
                             "check": c.check.text,
                             "check_passed": "" if c.passed is None else c.passed,
                             "undecided": c.undecided, "measured": c.measured})
    return pd.DataFrame(rows)


def write_claims(results: list[ClaimResult], json_path, csv_path=None) -> Path:
    """Write claim results as JSON (what the report reads) and, optionally, a CSV table."""
    text = json.dumps([r.as_dict() for r in results], indent=1, default=_json_default,
                      ensure_ascii=False)
    path = atomic_write(json_path, lambda tmp: Path(tmp).write_text(text))
    if csv_path is not None:
        write_table(claims_frame(results), csv_path)
    return path


def write_readings(results: dict[str, list[ClaimResult]], json_path, csv_path=None) -> Path:
    """Write the claims under every reading as JSON ``{reading: [claim, ...]}`` (what the
    report reads) and, optionally, the claim × reading table as CSV."""
    data = {name: [r.as_dict() for r in rs] for name, rs in results.items()}
    text = json.dumps(data, indent=1, default=_json_default, ensure_ascii=False)
    path = atomic_write(json_path, lambda tmp: Path(tmp).write_text(text))
    if csv_path is not None:
        write_table(readings_frame(results), csv_path)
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

