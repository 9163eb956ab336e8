"""Why a claim of the source paper is not reproduced: its physical reason, from the measurements.

Each reason takes (indicator table, ``{sweep: {dimension: dotted key}}``, the check results) and
returns the text: what was measured and the mechanism that explains it. The numbers come from
the table, so the text follows the study; the prose is specific to the paper's claims
(:mod:`elastokin.study.paper`).
"""

from __future__ import annotations

import numpy as np

from ..model.materials import builtin_materials
from ..quantities import ERROR_QUANTITIES, format_quantity
from .checks import CheckResult, find_sweep
from .indicators import select

MATERIALS = ("materials.platform", "materials.links")
"""The keys of the sweep over platform and link materials."""


def _an(word: str) -> str:
    return ("an " if str(word)[:1].lower() in "aeiou" else "a ") + str(word)


def _sweep_dims(sweep_parameters, keys: tuple[str, ...]):
    name = find_sweep(keys, sweep_parameters)
    dims = [next(d for d, k in sweep_parameters[name].items() if k == key) for key in keys]
    return name, dims


def _change(table, sweep, dim, quantity, statistic, limb="") -> float:
    r = select(table, sweep, quantity, statistic, limb).sort_values(dim)
    return float(r["value"].iloc[-1] / r["value"].iloc[0] - 1)


def _failed(checks) -> list[CheckResult]:
    return [c for c in checks if c.passed is False]


def _quasi_static_note(table) -> str:
    """Why the errors follow the static sag: the base case's numbers."""
    mean = select(table, None, "displacement_error", "mean")["value"].iloc[0]
    mx = select(table, None, "displacement_error", "max")["value"].iloc[0]
    f1 = select(table, None, "first_natural_frequency", "min")["value"].iloc[0]
    text = (f"In the base case the displacement error stays within {(mx - mean) / mean:.0%} of "
            f"its mean ({format_quantity(mean, 'm')})")
    v = select(table, None, "velocity_error", "dynamic_share")
    a = select(table, None, "acceleration_error", "dynamic_share")
    if len(v) and len(a):
        text += (f", and only {v['value'].iloc[0]:.1%} of the velocity error and "
                 f"{a['value'].iloc[0]:.0%} of the acceleration error is vibration above "
                 f"{f1 / 4:.0f} Hz (a quarter of the first natural frequency, at least "
                 f"{f1:.0f} Hz)")
    if len(v) and v["value"].iloc[0] > 0.1:
        return text + ": the response vibrates, beyond the static sag under gravity."
    return (text + ": the motion along the path is too slow to excite the structure, so the "
            "errors are the static sag under gravity and its rates of change as the pose "
            "changes.")


def reason_mass_errors(table, sp, checks):
    sweep, (dim,) = _sweep_dims(sp, ("platform.mass",))
    masses = select(table, sweep, "displacement_error", "mean")[dim].astype(float)
    rel = {q: _change(table, sweep, dim, q, "mean") for q in ERROR_QUANTITIES}
    return (f"As the platform mass grows by {masses.max() / masses.min() - 1:.0%}, the mean "
            f"displacement, velocity and acceleration errors grow alike, by "
            f"{rel['displacement_error']:+.0%}, {rel['velocity_error']:+.0%} and "
            f"{rel['acceleration_error']:+.0%}. " + _quasi_static_note(table) +
            " All three scale with the weight the links carry. The paper's explanation (a "
            "heavier platform absorbs vibration energy and damps the fluctuations) needs a "
            "vibration-dominated response, which this trajectory does not produce.")


def reason_radius_errors(table, sp, checks):
    sweep, (dim,) = _sweep_dims(sp, ("section.radius",))
    rel = {q: _change(table, sweep, dim, q, "mean") for q in ERROR_QUANTITIES}
    return (f"Over the radius sweep the mean displacement, velocity and acceleration errors "
            f"change alike, by {rel['displacement_error']:+.0%}, {rel['velocity_error']:+.0%} "
            f"and {rel['acceleration_error']:+.0%}. " + _quasi_static_note(table) +
            " A thicker link is stiffer (axial stiffness ∝ r², bending stiffness ∝ r⁴) under the "
            "same platform weight, so the sag and its rates fall together; the acceleration "
            "error has no reason to grow with the radius in a quasi-static response.")


def _youngs(name: str) -> float | None:
    m = builtin_materials().get(str(name))
    return m.youngs_modulus if m else None


def _materials_frame(table, sp, quantity, statistic, limb=""):
    sweep, (pdim, ldim) = _sweep_dims(sp, MATERIALS)
    r = select(table, sweep, quantity, statistic, limb).copy()
    return r, pdim, ldim


def _platform_masses(r, pdim) -> dict:
    if "platform_mass_kg" not in r.columns:
        return {}
    return r.groupby(pdim)["platform_mass_kg"].first().astype(float).to_dict()


def _describe_means(r, dim, units, masses=None, what="") -> str:
    means = r.groupby(dim)["value"].mean().sort_values()
    parts = []
    for k, v in means.items():
        extra = f", {masses[k]:.1f} kg" if masses and k in masses else ""
        parts.append(f"{format_quantity(v, units)} ({k}{what}{extra})")
    return ", ".join(parts)


def reason_materials_errors(table, sp, checks):
    r, pdim, ldim = _materials_frame(table, sp, "displacement_error", "mean")
    acc, _, _ = _materials_frame(table, sp, "acceleration_error", "mean")
    masses = _platform_masses(r, pdim)
    moduli = {k: _youngs(k) for k in r[ldim].unique()}
    e_text = ""
    if all(moduli.values()):
        e_text = (", the order of their Young's modulus (" +
                  ", ".join(f"{k} {v / 1e9:.0f} GPa" for k, v in
                            sorted(moduli.items(), key=lambda kv: -kv[1])) + ")")
    failed = {c.check.text for c in _failed(checks)}
    parts = []
    if any("displacement" in t for t in failed):
        top = r.loc[r["value"].idxmax()]
        al = r[(r[pdim] == "aluminium") & (r[ldim] == "aluminium")]
        parts.append(
            f"The largest mean displacement error, {format_quantity(top['value'], 'm')}, comes "
            f"with {_an(top[pdim])} platform on {top[ldim]} links"
            + (f", not with aluminium on aluminium ({format_quantity(al['value'].iloc[0], 'm')})"
               if len(al) else "") +
            ". The platform's geometry is fixed, so its material sets its mass; averaged over "
            "the link materials the error is " + _describe_means(r, pdim, "m", masses,
                                                                 " platform") +
            ": the sag follows the platform's weight"
            + (f", and the {min(masses, key=masses.get)} platform is the lightest" if masses
               else "") + ". Averaged over the platform materials it is "
            + _describe_means(r, ldim, "m", None, " links") + e_text + ".")
    if any("acceleration" in t for t in failed):
        low = acc.loc[acc["value"].idxmin()]
        share, _, _ = _materials_frame(table, sp, "acceleration_error", "dynamic_share")
        text = (f"The mean acceleration error is smallest with {_an(low[pdim])} platform on "
                f"{low[ldim]} links ({format_quantity(low['value'], 'm/s^2')}); averaged over the "
                "platform materials it is " + _describe_means(acc, ldim, "m/s^2", None, " links")
                + e_text + ".")
        if len(share):
            lo, hi = share.loc[share["value"].idxmin()], share.loc[share["value"].idxmax()]
            text += (f" Its vibrating share (above a quarter of the first natural frequency) "
                     f"goes from {lo['value']:.0%} ({lo[pdim]} platform, {lo[ldim]} links) to "
                     f"{hi['value']:.0%} ({hi[pdim]} platform, {hi[ldim]} links): whether it is "
                     "the rate of the sag or a vibration of the platform on its links, it "
                     "grows with the platform's weight and the links' compliance, so the "
                     "stiffest links give the smallest"
                     + (", and copper links, less stiff than steel, cannot." if
                        (moduli.get("copper") or 0) < (moduli.get("steel") or 0) else "."))
        parts.append(text)
    return " ".join(parts) or reason_measured(table, sp, checks)


def reason_materials_stress(table, sp, checks):
    r, pdim, _ = _materials_frame(table, sp, "equivalent_stress", "mean", "1")
    masses = _platform_masses(r, pdim)
    by_link = r.groupby(pdim)["value"].agg(lambda v: v.max() / v.min() - 1)
    return (f"At a fixed platform material the link material changes the mean stress of limb 1 "
            f"by at most {by_link.max():.0%} (a statically loaded frame of one material shares "
            f"its load independently of the modulus; only the links' own weight changes), but "
            f"the platform material changes it by a factor of "
            f"{r.groupby(pdim)['value'].mean().max() / r.groupby(pdim)['value'].mean().min():.1f}"
            f": averaged over the link materials it is "
            + _describe_means(r, pdim, "Pa", masses, " platform") +
            ". With the platform's geometry fixed its mass scales with its density, and the "
            "stress is carried by that weight. The paper's 'little influence' describes the "
            f"link material (at most {by_link.max():.0%}), not the platform material.")


def reason_materials_frequency(table, sp, checks):
    r, pdim, ldim = _materials_frame(table, sp, "first_natural_frequency", "mean")
    hi, lo = r.loc[r["value"].idxmax()], r.loc[r["value"].idxmin()]
    ss = r[(r[pdim] == "steel") & (r[ldim] == "steel")]
    text = (f"The highest mean first natural frequency, {hi['value']:.1f} Hz, comes with "
            f"{_an(hi[pdim])} platform on {hi[ldim]} links"
            + (f" (steel on steel: {ss['value'].iloc[0]:.1f} Hz)" if len(ss) else "") +
            f", the lowest, {lo['value']:.1f} Hz, with {_an(lo[pdim])} platform on {lo[ldim]} "
            "links. The first mode is the rigid platform on the link springs, f1 ∝ √(k/m): the "
            "links' Young's modulus sets k and the platform, whose mass scales with its density "
            "at fixed geometry, sets m.")
    moduli = r[ldim].map(_youngs)
    if "platform_mass_kg" in r.columns and moduli.notna().all():
        from scipy.stats import spearmanr  # here: scipy.stats takes a second to import

        proxy = np.sqrt(moduli.astype(float) / r["platform_mass_kg"].astype(float))
        rho = spearmanr(proxy, r["value"])[0]
        text += (f" Over the nine combinations f1 ranks with √(E_link / m_platform) (Spearman "
                 f"ρ = {rho:.2f}); a steel platform is "
                 f"{r[r[pdim] == 'steel']['platform_mass_kg'].iloc[0] / r[r[pdim] == 'aluminium']['platform_mass_kg'].iloc[0]:.1f}"
                 " times heavier than the aluminium one, so steel on steel is not the stiffest "
                 "per unit mass, and the lowest frequency pairs the heaviest platform with the "
                 "most compliant links."
                 if (r[pdim] == "steel").any() and (r[pdim] == "aluminium").any() else "")
    return text


def reason_measured(table, sp, checks):
    """The fallback: the measurements that contradict the claim."""
    return "Measured: " + "; ".join(c.measured for c in _failed(checks)) + "."

