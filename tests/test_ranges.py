"""The range of double precision at a case's boundary (:mod:`elastokin.solve.ranges`).

The truth here is IEEE 754 itself: the largest double is about 1.8e308, so a number above
√1.8e308 ≈ 1.34e154 overflows to inf when squared, and inf − inf or 0 × inf is NaN.
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from elastokin.errors import ElastokinError, NumericalRangeError
from elastokin.model.config import load_case
from elastokin.solve.case import (
    ModelValidityWarning,
    build_assembler,
    limb_kinematics,
    nominal_motion,
    simulate,
)
from elastokin.solve.ranges import RANGE, check_finite_results, check_range, most_extreme_input

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"


def test_the_range_keeps_squares_finite():
    with np.errstate(over="ignore"):
        assert np.isfinite(np.float64(RANGE) ** 2) and np.isinf(np.float64(1e155) ** 2)
    assert RANGE < math.sqrt(np.finfo(float).max)


@pytest.mark.parametrize("settings, expected", [
    ({"a": 1.0, "b": {"c": 2e11, "d": [0.3, 1e-6]}}, ("b.c", 2e11)),        # 11 > 6 decades
    ({"a": 1.0, "b": {"c": 2e11, "d": [0.3, 1e-13]}}, ("b.d.1", 1e-13)),    # small counts too
    ({"flag": True, "n": 0, "name": "x", "m": -1e40}, ("m", -1e40)),       # not bools, zeros
    ({"flag": True, "n": 0, "name": "x"}, None),
])
def test_the_most_extreme_input_is_farthest_from_one_in_decades(settings, expected):
    assert most_extreme_input(settings) == expected


def test_non_finite_results_name_the_history_the_instant_and_the_likely_input():
    time = np.arange(5) * 0.25
    stress = np.ones((5, 2, 3))
    stress[3, 1, 2] = np.inf
    with pytest.raises(NumericalRangeError) as info:
        check_finite_results({"platform": {"mass": 1e200}}, time,
                             {"displacement": np.zeros((5, 6)), "stress": stress})
    message = str(info.value)
    assert message.startswith("platform.mass: 1e+200")
    assert "stress non-finite from t = 0.75 s" in message
    assert isinstance(info.value, ElastokinError)       # the command line's one-line errors
    check_finite_results({}, time, {"stress": np.ones((5, 2)), "none": np.zeros((5, 0))})


def _structure(case):
    poses = nominal_motion(case, np.array([0.0, 0.5]))
    return poses, build_assembler(case, poses, limb_kinematics(case, poses)[0])


def test_the_reference_case_is_far_inside_the_range():
    case = load_case(REFERENCE)
    poses, assembler = _structure(case)
    check_range(case.settings, assembler, poses, 0, "t = 0 s")      # no error


@pytest.mark.parametrize("mass, refused", [(1e60, False), (1e100, True), (1e200, True)])
def test_a_platform_mass_is_refused_where_its_static_energy_leaves_the_range(mass, refused):
    # the static strain energy ½ Qᵀu grows as m² (weight m g over a fixed stiffness): about
    # 4e-3 J for 36.28 kg, so about 3e114 J at 1e60 kg (inside) and 3e194 J at 1e100 kg
    case = load_case(REFERENCE, [f"platform.mass={mass}"])
    poses, assembler = _structure(case)
    if refused:
        with pytest.raises(NumericalRangeError, match=re.escape(f"platform.mass: {mass:g}")):
            check_range(case.settings, assembler, poses, 0, "t = 0 s")
    else:
        check_range(case.settings, assembler, poses, 0, "t = 0 s")


def test_a_case_that_passes_the_range_runs_to_finite_results():
    # 1e60 kg: absurd, warned of as outside the linear model, but representable throughout
    case = load_case(REFERENCE, ["platform.mass=1e60", "trajectory.duration=0.01"])
    with pytest.warns(ModelValidityWarning) as caught:
        result = simulate(case)
    told = " ".join(str(w.message) for w in caught)
    assert "small-deformation assumption violated" in told and "Euler buckling load" in told
    assert np.isfinite(result.displacement_error).all()
    assert np.isfinite(result.balance.equation_residual).all()
