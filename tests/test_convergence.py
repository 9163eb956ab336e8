"""Convergence of the reference case under mesh refinement and step halving (observed orders
fitted from the data, as in scikit-fem's test_convergence)."""

from pathlib import Path

import numpy as np
import pytest

from elastokin.model.settings import read_settings
from elastokin.solve.convergence import mesh_study, observed_order, time_step_study

SETTINGS = read_settings(Path(__file__).parents[1] / "config" / "reference.yaml")


def test_observed_order_recovers_a_known_rate():
    h = 1.0 / np.array([2, 4, 8, 16])
    assert observed_order(h, 3.0 + 0.5 * h**3) == pytest.approx(3.0, abs=1e-9)
    assert np.isnan(observed_order(h, np.full(4, 3.0), floor=1e-12))


@pytest.fixture(scope="module")
def mesh():
    return mesh_study(SETTINGS, element_counts=(1, 2, 4, 8), duration=0.005)


def test_first_frequency_converges_at_the_elements_orders(mesh):
    # Euler–Bernoulli bending dominates the first mode: cubic Hermite (hermite3) converges at
    # O(h⁴), quintic (hermite5) at O(h⁸) (Strang & Fix, §1.6: eigenvalue error ∝ h^(2(p+1−m)))
    order = mesh.first_frequency_order
    assert 3.5 < float(order.sel(element="hermite3")) < 4.5
    assert 7.0 < float(order.sel(element="hermite5")) < 9.0
    f = mesh.first_frequency
    # finite elements bound frequencies from above, and the two elements agree when refined
    assert np.all(np.diff(f.sel(element="hermite3").values) < 0)
    assert abs(float(f.sel(element="hermite5")[-1] / f.sel(element="hermite3")[-1]) - 1) < 1e-6


def test_peak_displacement_is_mesh_independent(mesh):
    # Hermite elements with consistent loads give exact nodal displacements of a uniform beam
    # under uniform and end loads (Tong 1969), so the platform sag is the same on every mesh
    d = mesh.peak_displacement_error.values
    assert np.ptp(d) < 1e-9 * d.max()


def test_peak_stress_converges(mesh):
    # curvature of cubic elements converges at O(h²); hermite5's curvature is a nodal DOF, and its
    # remaining O(h) error is the axial strain of the linear u field at the clamp
    order = mesh.peak_equivalent_stress_order
    assert 1.7 < float(order.sel(element="hermite3")) < 2.3
    assert 0.8 < float(order.sel(element="hermite5")) < 1.3
    s = mesh.peak_equivalent_stress
    assert abs(float(s.sel(element="hermite5")[1] / s.sel(element="hermite3")[-1]) - 1) < 2e-3


def test_time_step_halving_converges():
    ds = time_step_study(SETTINGS, time_steps=(2e-3, 1e-3, 5e-4, 2.5e-4), duration=0.1)
    # the peaks are quasi-static (t = 0) and do not depend on the step
    assert np.ptp(ds.peak_displacement_error.values) < 1e-12
    change = ds.displacement_error_change.values[:-1]
    assert np.all(np.diff(change) < 0)
    # Newmark is O(dt²) (see test_newmark_sdof); along the path the max-norm change of the
    # history is limited to about O(dt^1.4) by the start transient of modes above 1/dt, whose
    # amplitude falls only in proportion to dt
    assert 1.1 < float(ds.displacement_error_order) < 2.2
    assert change[-1] < 1e-6 * float(ds.peak_displacement_error[0])
