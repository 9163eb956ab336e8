"""The vocabulary of the claims: a check is a testable statement about the indicator table.

A :class:`Check` names its test; :data:`TESTS` maps each test's name to the function that
evaluates it on the rows of the table it concerns (one function a test, no chain of ifs). A
:class:`Claim` groups the checks of one statement of a paper; :mod:`elastokin.study.claims`
evaluates claims into verdicts, and :mod:`elastokin.study.paper` holds the source paper's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ..quantities import format_quantity
from ..quantities import label as _label
from .indicators import select
from .spec import BASE

Direction = Literal["rising", "falling", "flat"]
Verdict = Literal["reproduced", "not reproduced", "undecided", "not tested"]


@dataclass(frozen=True)
class Check:
    """One testable statement about the indicator table.

    ``test``:

    * ``trend``: ``quantity.statistic`` vs the swept parameter is ``expect`` (rising, falling,
      flat), the sign of a least-squares slope, flat when the fitted change over the sweep is
      below ``flat_tolerance`` of the mean; for ``limb='each'``, every limb.
    * ``argmax`` / ``argmin``: the case with the largest / smallest indicator has the parameter
      values ``expect`` (``{dotted key: value}``, a subset). Cases within ``tie_tolerance``
      (relative) of the extreme are tied: the check passes when every tied case has those
      values, fails when none has, and is undecided otherwise.
    * ``largest_limb``: the limb ``expect`` has the largest indicator (in every case of the sweep).
    * ``value``: the base case's indicator is within ``stress_tolerance`` of ``expect``.
    * ``spread``: the indicator's spread over the sweep, (max − min) / mean, is below
      ``little_influence_relative`` of its spread over the sweep of the parameters ``expect``
      (the radius sweep, say), for every limb; the absolute spread is stated beside it
      against ``little_influence``.
    * ``varies``: the base case's range along the path, (max − min) / mean, is above
      ``pose_variation``.

    ``parameters``: the dotted keys the sweep varies (``()``: the base case along its path).
    """

    text: str
    test: Literal["trend", "argmax", "argmin", "largest_limb", "value", "spread", "varies"]
    parameters: tuple[str, ...]
    quantity: str
    statistic: str
    expect: Any
    limb: str = ""


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims: its statement, figure and the checks that test it; ``reason``
    derives the physical reason from the measured table when the claim is not reproduced."""

    number: int
    figure: int
    statement: str
    checks: tuple[Check, ...]
    reason: Callable | None = None


@dataclass(frozen=True)
class CheckResult:
    check: Check
    passed: bool | None  # None: not tested (no such sweep), or undecided
    measured: str
    numbers: dict = field(default_factory=dict)
    undecided: bool = False
    """Tested, but no verdict: a tie, or two time steps that disagree."""


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: Verdict
    checks: tuple[CheckResult, ...]
    reason: str = ""

    def as_dict(self) -> dict:
        return {"number": self.claim.number, "figure": self.claim.figure,
                "statement": self.claim.statement, "verdict": self.verdict,
                "reason": self.reason,
                "checks": [{"text": c.check.text, "passed": c.passed, "measured": c.measured,
                            "numbers": c.numbers, "undecided": c.undecided}
                           for c in self.checks]}


def trend(x, y, flat_tolerance: float = 0.01) -> dict:
    """Direction of ``y`` as ``x`` grows: the sign of the least-squares slope, ``flat`` when the
    fitted change over the range of ``x`` is below ``flat_tolerance`` × mean |y|.

    >>> trend([1, 2, 3], [1.0, 2.0, 3.5])["direction"]
    'rising'
    >>> trend([1, 2, 3], [5.0, 5.001, 5.0])["direction"]
    'flat'
    """
    from scipy.stats import spearmanr

    x, y = np.asarray(x, float), np.asarray(y, float)
    order = np.argsort(x)
    x, y = x[order], y[order]
    slope = np.polyfit(x, y, 1)[0] if len(x) > 1 else 0.0
    scale = np.mean(np.abs(y))
    relative = slope * (x[-1] - x[0]) / scale if scale > 0 else 0.0
    direction = "flat" if abs(relative) < flat_tolerance else ("rising" if relative > 0
                                                                  else "falling")
    rho = float(spearmanr(x, y)[0]) if len(x) > 2 and np.ptp(y) > 0 else float("nan")
    return {"direction": direction, "relative_change": float(relative), "spearman": rho,
            "slope": float(slope), "first": float(y[0]), "last": float(y[-1]),
            "x_first": float(x[0]), "x_last": float(x[-1])}


def find_sweep(parameters: tuple[str, ...], sweep_parameters: dict) -> str | None:
    """The first sweep that varies exactly the keys ``parameters``."""
    for name, keys in sweep_parameters.items():
        if set(keys.values()) == set(parameters) and (parameters or not keys):
            return name
    return None


@dataclass(frozen=True)
class Rows:
    """What a test sees: the check, its rows of the indicator table and where they come from.

    ``sweep`` is the sweep that varies the check's parameters (None: the base case), ``keys`` its
    ``{dimension: dotted key}``; ``table`` the whole indicator table, ``options`` the thresholds.
    """

    check: Check
    rows: Any
    table: Any
    sweep: str | None
    keys: dict
    options: dict
    sweep_parameters: dict = field(default_factory=dict)

    @property
    def units(self) -> str:
        return self.rows["units"].iloc[0]

    def fmt(self, value) -> str:
        return format_quantity(value, self.units)

    @property
    def where(self) -> str:
        return f" (sweep {self.sweep!r})" if self.sweep else " (base case)"


def _trend(r: Rows) -> CheckResult:
    """The indicator vs the swept parameter is ``expect`` (rising, falling or flat)."""
    check, rows, fmt = r.check, r.rows, r.fmt
    (dim, key), = [(d, k) for d, k in r.keys.items() if k == check.parameters[0]]
    limbs = sorted(rows["limb"].unique()) if check.limb == "each" else [check.limb]
    parts, ok, numbers = [], True, {}
    for lb in limbs:
        part = rows[rows["limb"] == lb] if check.limb == "each" else rows
        t = trend(part[dim].astype(float), part["value"], r.options["flat_tolerance"])
        numbers[lb or "all"] = t
        ok &= t["direction"] == check.expect
        change = t["last"] / t["first"] - 1 if t["first"] else float("nan")
        parts.append(f"{'limb ' + lb + ': ' if lb else ''}{fmt(t['first'])} → "
                     f"{fmt(t['last'])} ({change:+.0%}; Spearman ρ = {t['spearman']:.2f})"
                     f": {t['direction']}")
    first = numbers[next(iter(numbers))]
    measured = (f"{_label(check.quantity, check.statistic)} as {key} goes "
                f"{first['x_first']:g} → {first['x_last']:g}: " + "; ".join(parts))
    if check.quantity.endswith("_error") and check.limb != "each":
        side = {}     # the claim names one statistic; the others shown beside it
        for statistic, shown in (("mean", "mean"), ("rms", "RMS"), ("max", "peak")):
            other = select(r.table, r.sweep, check.quantity, statistic, check.limb)
            if not other.empty:
                t = trend(other[dim].astype(float), other["value"],
                          r.options["flat_tolerance"])
                side[statistic] = t
                change = t["last"] / t["first"] - 1 if t["first"] else float("nan")
                parts.append(f"{shown} {t['direction']} ({change:+.0%})")
        numbers["statistics"] = side
        measured += " [" + ", ".join(parts[len(limbs):]) + "]"
    return CheckResult(check, bool(ok), measured, numbers)


def _extreme(r: Rows) -> CheckResult:
    """The case with the largest (``argmax``) or smallest (``argmin``) indicator has the
    parameter values ``expect``; cases within ``tie_tolerance`` of it are tied with it."""
    check, rows, fmt = r.check, r.rows, r.fmt
    largest = check.test == "argmax"
    values = rows["value"].astype(float)
    extreme = values.max() if largest else values.min()
    tol = r.options.get("tie_tolerance", 0.0) * abs(extreme)
    tied = rows[(values - extreme).abs() <= tol]
    found = [{key: row[dim] for dim, key in r.keys.items()} for _, row in tied.iterrows()]
    matches = [all(str(f.get(k)) == str(v) for k, v in check.expect.items()) for f in found]
    ok = True if all(matches) else (False if not any(matches) else None)

    def desc(f):
        return ", ".join(f"{k.split('.')[-1]} {v}" for k, v in f.items())

    other = values.min() if largest else values.max()
    which = "largest" if largest else "smallest"
    text = _label(check.quantity, check.statistic)
    if len(tied) > 1:
        measured = (f"{which} {text}: {fmt(extreme)}, a tie (within "
                    f"{r.options.get('tie_tolerance', 0.0):.0e} relative) of "
                    f"{len(tied)} cases: " + "; ".join(desc(f) for f in found)
                    + f" ({'smallest' if largest else 'largest'} {fmt(other)})")
    else:
        measured = (f"{which} {text}: {fmt(extreme)} with {desc(found[0])} "
                    f"({'smallest' if largest else 'largest'} {fmt(other)})")
    return CheckResult(check, ok, measured,
                       {"cases": list(tied["case"]), "tied": len(tied), "value": float(extreme),
                        **(found[0] if len(found) == 1 else {})},
                       undecided=ok is None)


def _largest_limb(r: Rows) -> CheckResult:
    """The limb ``expect`` has the largest indicator in every case of the sweep."""
    check, rows, fmt = r.check, r.rows, r.fmt
    winners = rows.loc[rows.groupby("case")["value"].idxmax()]
    ok = bool((winners["limb"] == str(check.expect)).all())
    counts = winners["limb"].value_counts()
    top = winners.sort_values("value").iloc[-1]
    base = winners[winners["case"] == BASE] if (winners["case"] == BASE).any() else \
        winners.iloc[[0]]
    b = base.iloc[0]
    ranking = rows[rows["case"] == b["case"]].sort_values("value", ascending=False)
    measured = (f"largest {_label(check.quantity, check.statistic)} on limb "
                f"{', '.join(f'{lb} ({n} of {len(winners)} cases)' for lb, n in counts.items())}"
                f"; case {b['case']!r}: " + ", ".join(f"limb {row.limb} {fmt(row.value)}"
                                                        for row in ranking.itertuples()))
    return CheckResult(check, ok, measured, {"largest_limb": dict(counts),
                                             "max": float(top["value"])})


def _value(r: Rows) -> CheckResult:
    """The base case's indicator is within ``stress_tolerance`` of ``expect``."""
    check, options = r.check, r.options
    value = float(r.rows["value"].iloc[0])
    target = options["stress_reference"] if check.expect is None else check.expect
    rel = value / target - 1
    ok = abs(rel) <= options["stress_tolerance"]
    measured = (f"{_label(check.quantity, check.statistic, check.limb)}{r.where}: "
                f"{r.fmt(value)} vs the paper's {r.fmt(target)} ({rel:+.0%}; tolerance "
                f"±{options['stress_tolerance']:.0%})")
    return CheckResult(check, bool(ok), measured, {"value": value, "relative": rel})


def _spreads(rows) -> dict:
    """(max − min) / mean |value| of each limb's indicator over the rows."""
    out = {}
    for lb, part in rows.groupby("limb"):
        v = part["value"].to_numpy(float)
        out[lb] = float(np.ptp(v) / np.mean(np.abs(v)))
    return out


def _spread(r: Rows) -> CheckResult:
    """The indicator's spread over the sweep is below ``little_influence_relative`` of its
    spread over the sweep of the parameters ``expect``, for every limb (without a reference
    sweep: below ``little_influence``)."""
    check, rows, options = r.check, r.rows, r.options
    spreads = _spreads(rows)
    largest = max(spreads.values())
    text = (f"spread (max − min)/mean of {_label(check.quantity, check.statistic)} over "
            f"{len(rows) // max(len(spreads), 1)} cases: "
            + ", ".join(f"{'limb ' + lb if lb else 'all'} {s:.0%}" for lb, s in spreads.items()))
    reference = find_sweep(tuple(check.expect or ()), r.sweep_parameters) if check.expect else None
    if reference is None:
        ok = largest < options["little_influence"]
        return CheckResult(check, bool(ok), text + f" (threshold {options['little_influence']:.0%})",
                           {"spread": spreads})
    ref = _spreads(select(r.table, reference, check.quantity, check.statistic, "*"))
    ratios = {lb: spreads[lb] / ref[lb] if ref.get(lb) else float("inf") for lb in spreads}
    worst = max(ratios, key=ratios.get)
    ok = ratios[worst] < options["little_influence_relative"]
    measured = (text + f"; against the {reference!r} sweep's "
                + ", ".join(f"{ref[lb]:.0%}" for lb in spreads if lb in ref)
                + f": ratio up to {ratios[worst]:.2f} (limb {worst}; threshold "
                f"{options['little_influence_relative']:g}); absolute threshold "
                f"{options['little_influence']:.0%} "
                f"{'met' if largest < options['little_influence'] else 'not met'}")
    return CheckResult(check, bool(ok), measured, {"spread": spreads, "reference": ref,
                                                   "ratio": ratios})


def _varies(r: Rows) -> CheckResult:
    """The base case's range along the path, (max − min) / mean, is above ``pose_variation``."""
    check, fmt = r.check, r.fmt
    stats = {s: float(select(r.table, r.sweep, check.quantity, s, check.limb)["value"].iloc[0])
             for s in ("min", "max", "mean")}
    rel = (stats["max"] - stats["min"]) / stats["mean"]
    ok = rel > r.options["pose_variation"]
    measured = (f"{check.quantity.replace('_', ' ')} along the path{r.where}: "
                f"{fmt(stats['min'])} to {fmt(stats['max'])} ({rel:.1%} of its mean "
                f"{fmt(stats['mean'])}; threshold {r.options['pose_variation']:.0%})")
    return CheckResult(check, bool(ok), measured, {**stats, "relative_range": rel})


TESTS: dict[str, Callable[[Rows], CheckResult]] = {
    "trend": _trend,
    "argmax": _extreme,
    "argmin": _extreme,
    "largest_limb": _largest_limb,
    "value": _value,
    "spread": _spread,
    "varies": _varies,
}
"""Each test of a :class:`Check`, by name: a function of its :class:`Rows`."""

ALL_LIMBS = ("largest_limb", "spread")
"""Tests that compare the limbs, so they see the rows of every limb."""


def evaluate_check(check: Check, table, sweep_parameters: dict, options: dict) -> CheckResult:
    """Evaluate ``check`` on the indicator ``table``: find the sweep that varies its parameters
    and its rows, then run its test (:data:`TESTS`).

    Returns a result that is ``passed=None`` (not tested) when the study has no such sweep, the
    sweep only one case, or the table no such indicator.
    """
    if check.test not in TESTS:
        raise ValueError(f"check.test: unknown test {check.test!r}; expected one of "
                         f"{', '.join(TESTS)}")
    if check.parameters:
        sweep = find_sweep(check.parameters, sweep_parameters)
        if sweep is None:
            return CheckResult(check, None, f"not tested: the study has no sweep over "
                                            f"{', '.join(check.parameters)}")
        keys = sweep_parameters[sweep]
    else:
        sweep, keys = None, {}
    limb = "*" if check.test in ALL_LIMBS or check.limb == "each" else check.limb
    rows = select(table, sweep, check.quantity, check.statistic, limb)
    if rows.empty:
        return CheckResult(check, None, f"not tested: no {_label(check.quantity, check.statistic)}"
                                        " in the indicator table")
    if check.parameters and rows["case"].nunique() < 2:
        # one case shows no trend, no extreme and no spread: "flat" or "fails" would be a
        # verdict on nothing
        return CheckResult(check, None, f"not tested: the sweep {sweep!r} has one case; a "
                                        "change with its parameters needs two or more")
    return TESTS[check.test](Rows(check, rows, table, sweep, keys, options, sweep_parameters))
