"""OpenSees side of the model option "compliant joints" (``validation/opensees_joints.py``).

Truths, and why each tolerance is that size:

* the rigid model, :meth:`OpenSeesRobot.frequencies` (tests/test_opensees.py checks it
  against elastokin): with every stiffness None the same OpenSees calls, so equal exactly;
  with huge stiffnesses the deviation is the springs' own compliance, first order in 1/k
  (measured 7.3e-6 at 1e14 N/m, 1e12 N·m/rad, and ten times less at ten times the
  stiffness, to 0.7 %);
* Rayleigh's monotonicity (Courant–Fischer min–max): the same mass with a stiffness that is
  smaller as a quadratic form, or the rigid joint released into a spring, gives lower or equal
  eigenvalues, mode by mode;
* closed forms of the Euler–Bernoulli cantilever: the tip deflection on a compliant clamp,
  δ = P L³/(3EI) + P L²/k_r + P/k_t (cubic elements: exact, round-off 1e-13); and, for the
  spherical spring, the clamped–free frequencies (β₁L)² √(EI/ρA)/(2π L²), β₁L = 1.8751040687,
  of the links cut loose from the platform by a weak joint (8 elements: the consistent-mass
  FE lies above them by its h⁴ discretization error, 3.3e-5 at 4 elements, 2.0e-6 at 8).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from elastokin.validation import opensees_model as vm

try:
    vm.import_opensees()
except ImportError as exc:  # pragma: no cover - depends on the machine
    pytest.skip(f"OpenSeesPy cannot be imported here: {exc}", allow_module_level=True)

from elastokin.validation.opensees_joints import (
    compliant_robot_frequencies,
    spring_cantilever_tip_deflection,
)

pytestmark = pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")

N_E, N_MODES = 4, 8
RIGID = {"clamp_translation": None, "clamp_rotation": None, "spherical_translation": None}
SPRINGS = {"clamp_translation": (1e7, 1e6), "clamp_rotation": (1e5, 1e4),
           "spherical_translation": (1e7, 1e6)}


@pytest.fixture(scope="module", autouse=True)
def _one_blas_thread():
    with vm.single_threaded_blas():
        yield


@cache
def _structure():
    # the reference case (20 mm links) at the home pose of the circle, as tests/test_opensees.py
    return vm.pose_structure(vm.case_at_pose(vm.CIRCLE_POSES["home"], 0.020, "hermite3", N_E))


@cache
def _rigid() -> np.ndarray:
    return vm.OpenSeesRobot(_structure(), N_E).frequencies(N_MODES)


def _compliant(n_elements=N_E, n_modes=N_MODES, **stiffness) -> np.ndarray:
    return compliant_robot_frequencies(_structure(), n_elements, n_modes, **{**RIGID, **stiffness})


def test_all_rigid_is_the_rigid_model_exactly():
    # truth: OpenSeesRobot.frequencies; None passes every call through unchanged
    assert np.array_equal(_compliant(), _rigid())


def test_huge_stiffnesses_recover_the_rigid_model_to_first_order():
    # truth: OpenSeesRobot.frequencies; the gap is the springs' compliance, ∝ 1/k
    stiff = _compliant(clamp_translation=1e14, clamp_rotation=1e12, spherical_translation=1e14)
    assert np.all(stiff <= _rigid())
    assert stiff == pytest.approx(_rigid(), rel=1e-5)
    softer = _compliant(clamp_translation=1e13, clamp_rotation=1e11, spherical_translation=1e13)
    assert (_rigid() - softer) / (_rigid() - stiff) == pytest.approx(10.0, rel=2e-2)


@pytest.mark.parametrize("name", sorted(SPRINGS))
def test_each_spring_lowers_every_frequency_more_when_softer(name):
    # truth: Rayleigh's monotonicity (Courant–Fischer), mode by mode
    stiff, soft = (_compliant(**{name: k}) for k in SPRINGS[name])
    assert np.all(stiff < _rigid()) and np.all(soft < stiff)


@pytest.mark.parametrize("n_elements", [1, 4])
@pytest.mark.parametrize("k_t, k_r", [(None, None), (1e7, None), (None, 1e5), (1e7, 1e5)])
def test_cantilever_tip_deflection_on_a_compliant_clamp(k_t, k_r, n_elements):
    # truth: δ = P L³/(3EI) + P L²/k_r + P/k_t (beam, root rotation P L/k_r, root shift P/k_t)
    E, r, L, P = 206e9, 0.02, 0.841, 100.0
    exact = P * L**3 / (3 * E * np.pi * r**4 / 4)
    exact += (0.0 if k_r is None else P * L**2 / k_r) + (0.0 if k_t is None else P / k_t)
    got = spring_cantilever_tip_deflection(E, r, L, P, n_elements, k_t, k_r)
    assert got == pytest.approx(exact, rel=1e-12)


def test_weak_spherical_joints_leave_clamped_free_links():
    # truth: the clamped–free Euler–Bernoulli beam, β₁L = 1.8751040687 (two planes per link);
    # the platform on 5 springs of 1e-2 N/m has its 6 modes below 0.01 Hz
    s = _structure()
    length = np.linalg.norm(s.joints - s.exits, axis=1)
    beta = 1.8751040687119611
    exact = np.sort(np.repeat(beta**2 / (2 * np.pi * length**2)
                              * np.sqrt(s.E * s.second_moment / (s.rho * s.area)), 2))
    f = _compliant(8, 6 + exact.size, spherical_translation=1e-2)
    assert np.all(f[:6] < 1e-2)
    assert np.all(f[6:] > exact) and f[6:] == pytest.approx(exact, rel=3e-6)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.inf, np.nan])
def test_a_stiffness_must_be_positive_and_finite(bad):
    with pytest.raises(ValueError, match="clamp_rotation"):
        _compliant(clamp_rotation=bad)
