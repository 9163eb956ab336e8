"""Readings of the paper and fair tests of its claims: ties reported as ties, "little influence"
judged against another sweep's spread, acceleration verdicts only where two time steps agree,
and readings that share the cases they have in common."""

import copy
import warnings
from pathlib import Path

import pandas as pd
import pytest

from elastokin.model.settings import read_settings
from elastokin.study.checks import Check, CheckResult, Claim, ClaimResult, evaluate_check
from elastokin.study.claims import converged, verdict_of
from elastokin.study.readings import AS_CONFIGURED, reading_table
from elastokin.study.spec import BASE, DEFAULT_CLAIM_OPTIONS, build_study

TINY = Path(__file__).parents[1] / "config" / "tiny.yaml"
MATERIALS = ("materials.platform", "materials.links")
KEYS = {"materials": {"platform_material": "materials.platform",
                      "link_material": "materials.links"},
        "link_radius": {"link_radius": "section.radius"}}


def materials_table(values, quantity="displacement_error", statistic="mean", limb=""):
    """An indicator table of a 3 x 3 materials sweep with the given values (platform-major)."""
    rows = []
    names = ("steel", "aluminium", "copper")
    for i, p in enumerate(names):
        for j, link in enumerate(names):
            rows.append({"sweep": "materials", "case": f"{p}-{link}", "platform_material": p,
                         "link_material": link, "quantity": quantity, "statistic": statistic,
                         "limb": limb, "value": values[3 * i + j], "units": "m"})
    return pd.DataFrame(rows)


def extreme(test, expect, values):
    check = Check("t", test, MATERIALS, "displacement_error", "mean", expect)
    return evaluate_check(check, materials_table(values), KEYS, DEFAULT_CLAIM_OPTIONS)


def test_an_exact_tie_is_a_tie_not_a_pick():
    """The platform material without effect (the platform mass fixed): the three aluminium-link
    cases tie for the largest value. A claim naming the platform's material too is undecided;
    one naming the links only holds for every tied case, so it passes."""
    v = [1.0, 3.0, 2.0] * 3      # every platform material gives the same three values
    both = extreme("argmax", {"materials.platform": "aluminium",
                              "materials.links": "aluminium"}, v)
    assert both.passed is None and both.undecided and both.numbers["tied"] == 3
    assert "a tie" in both.measured
    links = extreme("argmax", {"materials.links": "aluminium"}, v)
    assert links.passed is True and links.numbers["tied"] == 3
    steel = extreme("argmax", {"materials.links": "steel"}, v)
    assert steel.passed is False


def test_values_apart_by_more_than_the_tolerance_are_not_tied():
    """1e-6 relative is the stated tolerance: 1 + 1e-5 is a distinct maximum, 1 + 1e-8 a tie."""
    assert extreme("argmax", {"materials.platform": "steel", "materials.links": "steel"},
                   [1 + 1e-5] + [1.0] * 8).passed is True
    tie = extreme("argmax", {"materials.platform": "steel", "materials.links": "steel"},
                  [1 + 1e-8] + [1.0] * 8)
    assert tie.undecided and tie.numbers["tied"] == 9


def test_little_influence_is_judged_against_the_radius_sweep():
    """A 12 % spread over the materials is more than the 10 % absolute threshold but small
    beside the radius sweep's 120 %: ratio 0.09 < 0.25, little influence. Against a radius sweep
    spreading 30 % the ratio is 0.4: not little."""
    check = Check("t", "spread", MATERIALS, "equivalent_stress", "mean", ("section.radius",))
    materials = materials_table([1.0, 1.12, 1.06] * 3, "equivalent_stress", "mean", "1")

    def radius(spread):
        lo, hi = 1.0 - spread / 2, 1.0 + spread / 2
        return pd.DataFrame([{"sweep": "link_radius", "case": f"r{k}", "link_radius": r,
                              "quantity": "equivalent_stress", "statistic": "mean", "limb": "1",
                              "value": v, "units": "Pa"}
                             for k, (r, v) in enumerate([(0.016, hi), (0.02, 1.0),
                                                         (0.024, lo)])])

    wide = evaluate_check(check, pd.concat([materials, radius(1.2)]), KEYS,
                          DEFAULT_CLAIM_OPTIONS)
    assert wide.passed is True
    assert wide.numbers["ratio"]["1"] == pytest.approx(0.12 / 1.06 / 1.2, rel=1e-9)
    assert "absolute threshold 10% not met" in wide.measured
    narrow = evaluate_check(check, pd.concat([materials, radius(0.3)]), KEYS,
                            DEFAULT_CLAIM_OPTIONS)
    assert narrow.passed is False


def result(passed, quantity="acceleration_error"):
    check = Check("t", "trend", ("platform.mass",), quantity, "mean", "falling")
    claim = Claim(1, 3, "s", (check,))
    checks = (CheckResult(check, passed, "mean acceleration error as m goes: x"),)
    return ClaimResult(claim, verdict_of(checks), checks)


def test_acceleration_verdicts_need_two_time_steps_that_agree():
    """Same verdict at dt and dt/2: kept. A verdict that flips: undecided, and the claim with
    it. No half-step result: undecided too. Other quantities are not touched."""
    assert converged(result(True), result(True)).verdict == "reproduced"
    assert converged(result(False), result(False)).verdict == "not reproduced"
    flipped = converged(result(True), result(False))
    assert flipped.verdict == "undecided" and flipped.checks[0].undecided
    assert "changes with the time step" in flipped.checks[0].measured
    assert converged(result(True), None).verdict == "undecided"
    assert converged(result(True, "displacement_error"), None).verdict == "reproduced"


@pytest.fixture(scope="module")
def tiny_config():
    return read_settings(TINY)


def test_readings_share_the_cases_they_have_in_common(tiny_config):
    """A reading at fixed platform mass (the platform's reference material follows its
    material) over the tiny study's link materials: its aluminium-platform cases are the
    study's own (the same case names), its half-step sweeps run at dt / 2, and a reading
    table relabels its sweeps and base case as the study's."""
    config = copy.deepcopy(tiny_config)
    config["readings"] = {
        "mass_fixed": {"description": "fixed platform mass", "sweeps": {"link_material": {
            "product": {
                "materials.platform": {"values": ["steel", "aluminium"],
                                       "name": "platform_material",
                                       "also": ["platform.reference_material"]},
                "materials.links": {"values": ["steel", "aluminium"],
                                    "name": "link_material"}}}}},
        "from_rest": {"overrides": {"integration.initial_state": "rest"},
                      "time_step_check": False}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        study = build_study(config, TINY.parent)
    own = study.readings[AS_CONFIGURED]
    fixed = study.readings["mass_fixed"]
    rest = study.readings["from_rest"]
    assert fixed.sweeps["platform_mass"] == "platform_mass"        # unchanged: shared
    sweep = study.sweeps[fixed.sweeps["link_material"]]
    assert set(study.sweeps["link_material"].cases) <= set(sweep.cases)
    steel = [c for c in sweep.cases if "platform_reference_material-steel" in c]
    assert len(steel) == 2
    assert study.case_settings(steel[0])["platform"]["reference_material"] == "steel"
    half = study.sweeps[own.half_step_sweeps["platform_mass"]]
    dt = study.base_settings["integration"]["time_step"]
    assert study.case_settings(half.cases[0])["integration"]["time_step"] == dt / 2
    assert rest.half_step_sweeps == {} and rest.base_case != BASE
    assert study.case_settings(rest.base_case)["integration"]["initial_state"] == "rest"

    table = pd.DataFrame([
        {"sweep": rest.sweeps["pose"], "case": rest.base_case, "quantity": "q", "value": 1.0},
        {"sweep": "pose", "case": BASE, "quantity": "q", "value": 2.0}])
    t = reading_table(table, rest)
    assert list(t["sweep"]) == ["pose"] and list(t["case"]) == [BASE]
    assert list(t["value"]) == [1.0]


def test_the_half_step_twins_keep_their_indicators_only_unless_another_sweep_needs_more(
        tiny_config):
    """The cases that only a reading's half-step sweeps contain store their indicators (the
    verdicts' convergence check needs nothing else), so those sweeps read the chunks'
    summaries; a half-step case that a sweep of histories also holds keeps its histories."""
    config = copy.deepcopy(tiny_config)
    dt = config["overrides"]["integration.time_step"]
    # a study sweep of the time step: its dt / 2 case is also the half-step twin of the base
    config["sweeps"]["time_step"] = {"description": "two time steps", "parameters": {
        "integration.time_step": {"values": [dt, dt / 2], "units": "s",
                                  "long_name": "time step"}}}
    config["readings"] = {"from_rest": {"overrides": {"integration.initial_state": "rest"}}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        study = build_study(config, TINY.parent)
    twins = {s for r in study.readings.values() for s in r.half_step_sweeps.values()}
    others = {c for name, sweep in study.sweeps.items() if name not in twins
              for c in sweep.cases}
    twin_cases = {c for name in twins for c in study.sweeps[name].cases}
    shared = twin_cases & others
    assert len(twins) == 8 and shared                # both readings' twins of four sweeps
    assert set(study.time_step_check_cases) == twin_cases - others
    for case in twin_cases - shared:
        assert study.case_settings(case)["integration"]["time_step"] == dt / 2
        assert study.stores_indicators_only(case)
    assert not any(study.stores_indicators_only(c) for c in shared)
    assert not study.stores_indicators_only(BASE)
    assert not any(study.stores_indicators_only(c) for c in others
                   if c not in study.sensitivity_cases)
    for name in twins:
        held = set(study.sweeps[name].cases)
        assert study.sweep_of_indicators(name) == (not held <= shared)
    for name in set(study.sweeps) - twins:
        assert not study.sweep_of_indicators(name)
