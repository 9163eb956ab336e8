"""Sobol sensitivity through the code that runs the solver's cases, with the solver swapped for
the Ishigami function, whose indices are known in closed form.

Truth (Ishigami & Homma 1990; Sobol' & Levitan 1999, as in SALib's own tests):
f = sin x1 + a sin² x2 + b x3⁴ sin x1, x_i uniform on [−π, π], a = 7, b = 0.1:
V1 = ½ (1 + b π⁴/5)², V2 = a²/8, V13 = b² π⁸ (1/18 − 1/50), V = V1 + V2 + V13;
S1 = V1/V, S2 = V2/V, S3 = 0; ST1 = (V1 + V13)/V, ST2 = V2/V, ST3 = V13/V. A fourth input
that f does not use has both indices zero.
"""

import math

import numpy as np
import pandas as pd
import pytest

from elastokin.errors import ConfigError
from elastokin.study.sensitivity import (
    SobolParameter,
    SobolSpec,
    outputs_of,
    ranking,
    run_sensitivity,
    sobol_spec,
)

A, B = 7.0, 0.1
V1 = 0.5 * (1 + B * math.pi**4 / 5) ** 2
V2 = A**2 / 8
V13 = B**2 * math.pi**8 * (1 / 18 - 1 / 50)
V = V1 + V2 + V13
FIRST = {"x1": V1 / V, "x2": V2 / V, "x3": 0.0, "unused": 0.0}
TOTAL = {"x1": (V1 + V13) / V, "x2": V2 / V, "x3": V13 / V, "unused": 0.0}


def ishigami(points):
    """The model of the test: each point is ``{dotted key: value}``, as the solver gets it."""
    x = np.array([[p["k.x1"], p["k.x2"], p["k.x3"]] for p in points])
    f = np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])
    return f[:, None]


@pytest.fixture(scope="module")
def indices():
    spec = SobolSpec(parameters=tuple(
        SobolParameter(key=f"k.{n}", name=n, low=-math.pi, high=math.pi)
        for n in ("x1", "x2", "x3", "unused")), base_samples=4096, outputs=("ishigami",),
        resamples=100)
    return spec, run_sensitivity(spec, ishigami)


def test_a_kept_sample_is_the_sample_and_follows_what_makes_it(tmp_path, monkeypatch):
    # the workflow keeps the sample between its starts: it must be SALib's, bit for bit, read
    # back without SALib, and drawn anew for another spec or from a damaged file
    import dataclasses

    import SALib.sample.sobol

    from elastokin.study.sensitivity import sample

    spec = SobolSpec(parameters=tuple(
        SobolParameter(key=f"k.{n}", name=n, low=-1.0, high=2.0) for n in ("a", "b", "c")),
        base_samples=64, outputs=("ishigami",))
    drawn = sample(spec)
    np.testing.assert_array_equal(sample(spec, tmp_path), drawn)
    assert len(list(tmp_path.glob("sobol-*.npy"))) == 1
    with monkeypatch.context() as m:
        m.setattr(SALib.sample.sobol, "sample", lambda *a, **k: pytest.fail("drawn again"))
        np.testing.assert_array_equal(sample(spec, tmp_path), drawn)
    for other in (dataclasses.replace(spec, seed=spec.seed + 1),
                  dataclasses.replace(spec, base_samples=128)):
        np.testing.assert_array_equal(sample(other, tmp_path), sample(other))
    assert len(list(tmp_path.glob("sobol-*.npy"))) == 3
    for path in tmp_path.glob("sobol-*.npy"):
        path.write_bytes(b"not an array")
    np.testing.assert_array_equal(sample(spec, tmp_path), drawn)


def test_ishigami_indices_match_the_closed_form(indices):
    _, ds = indices
    last = ds.isel(base_samples=-1).sel(output="ishigami")
    for name, first in FIRST.items():
        s1, st = float(last.first_order.sel(parameter=name)), float(last.total.sel(parameter=name))
        c1 = float(last.first_order_confidence.sel(parameter=name))
        ct = float(last.total_confidence.sel(parameter=name))
        # the estimate within its own interval (×3) or 0.02, whichever is wider
        assert abs(s1 - first) < max(3 * c1, 0.02), (name, s1, first, c1)
        assert abs(st - TOTAL[name]) < max(3 * ct, 0.02), (name, st, TOTAL[name], ct)


def test_an_unused_parameter_has_a_total_index_near_zero(indices):
    _, ds = indices
    assert abs(float(ds.total.sel(output="ishigami", parameter="unused").isel(
        base_samples=-1))) < 1e-3


def test_the_indices_converge_with_the_sample_size(indices):
    spec, ds = indices
    assert list(ds.base_samples.values) == spec.sample_sizes == [8 * 2**k for k in range(10)]
    err = [abs(float(ds.total.sel(output="ishigami", parameter="x1", base_samples=n))
               - TOTAL["x1"]) for n in (64, 4096)]
    width = ds.total_confidence.sel(output="ishigami", parameter="x2")
    assert err[1] < err[0] and float(width.isel(base_samples=-1)) < float(width.isel(
        base_samples=2))


def test_ranking_orders_by_total_index(indices):
    _, ds = indices
    (entry,) = ranking(ds)
    assert [p["parameter"] for p in entry["parameters"]] == ["x1", "x2", "x3", "unused"]


def test_every_variable_has_units_and_a_long_name(indices):
    _, ds = indices
    for name, da in ds.variables.items():
        assert "long_name" in da.attrs, name
        if da.dtype.kind == "f" and "units" not in da.attrs:
            # columns of different units (no udunits string): the units are a label along a dim
            labels = [c for c in ("parameter_units", "output_units") if c in da.attrs["comment"]]
            assert labels and ds[labels[0]].dims[0] in da.dims, name
        elif da.dtype.kind == "f":
            assert da.attrs["units"], name


def test_outputs_come_from_the_indicator_table():
    table = pd.DataFrame({
        "case": ["a", "a", "b", "b", "a", "b"],
        "quantity": ["equivalent_stress"] * 4 + ["first_natural_frequency"] * 2,
        "statistic": ["max"] * 4 + ["min"] * 2,
        "limb": ["1", "2", "1", "2", "", ""],
        "value": [5.0, 7.0, 3.0, 2.0, 90.0, 80.0]})
    Y = outputs_of(table, ["b", "a"], ["peak_stress", "lowest_first_frequency"])
    np.testing.assert_array_equal(Y, [[3.0, 80.0], [7.0, 90.0]])   # the most loaded limb


@pytest.mark.parametrize("config, message", [
    ({"parameters": {"platform.mass": {"range": [40, 30]}, "section.radius": [0.01, 0.02]}},
     "sensitivity.parameters.platform.mass.range: expected [low, high] with low < high"),
    ({"parameters": {"platform.mass": [30, 40]}}, "expected at least two parameters"),
    ({"parameters": {"a.b": [0, 1], "c.d": [0, 1]}, "base_samples": 48},
     "sensitivity.base_samples: expected a power of 2 >= 8, got 48"),
    ({"parameters": {"a.b": [0, 1], "c.d": [0, 1]}, "outputs": ["speed"]},
     "sensitivity.outputs: unknown output 'speed'"),
])
def test_bad_sensitivity_settings_are_refused(config, message):
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        sobol_spec(config)


def test_a_study_with_a_sensitivity_section_has_its_sample_as_cases():
    from test_workflow import TINY

    from elastokin.study.sensitivity import points, sample
    from elastokin.study.spec import load_study

    study = load_study(TINY)
    spec = study.sensitivity
    assert spec is not None and len(study.sensitivity_cases) == spec.n_cases == 8 * 4
    first = study.case_settings(study.sensitivity_cases[0])
    point = points(spec, sample(spec))[0]
    assert first["platform"]["mass"] == point["platform.mass"]
    assert first["section"]["radius"] == point["section.radius"]
    assert all(study.stores_indicators_only(c) for c in study.sensitivity_cases)
    chunked = [c for cases in study.chunks.values() for c in cases]
    assert set(study.sensitivity_cases) <= set(chunked)
