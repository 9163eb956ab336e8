"""The model-variant table (elastokin.solve.variants) and its report rows.

Truth: the default row is the case run as today (simulate() of the same settings, compared
exactly: the default model must be unchanged bit for bit); the option's row is the same case
with the option on. The sizes of the changes are the physics of docs/model.md §7.3 (links far
below their buckling load: changes below 1e-4), not pinned numbers.
"""

import numpy as np
import pytest

from elastokin.model.config import build_case
from elastokin.model.settings import apply_overrides, read_settings
from elastokin.present.report.variants import model_variants_context
from elastokin.solve.case import simulate
from elastokin.solve.variants import model_variants


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_model_variant_table_of_a_short_case():
    settings = apply_overrides(read_settings("config/reference.yaml"),
                               ["trajectory.duration=0.02", "modal.n_instants=3"])
    table = model_variants(settings)
    assert list(table["variant"]) == ["default", "geometric_stiffness", "default_hermite3",
                                      "shear_deformation", "joint_stiffness"]
    assert list(table["reference"]) == ["default", "default", "default", "default_hermite3",
                                        "default"]
    assert table["setting"].iloc[0] == "" and table["setting"].iloc[3] == (
        "model.shear_deformation = true; discretization.element = hermite3")
    today = simulate(build_case(settings))
    default = table.iloc[0]
    assert default["f1_min_hz"] == today.natural_frequency[:, 0].min()
    assert default["peak_stress_pa"] == today.equivalent_stress.max()
    assert default["peak_displacement_m"] == np.linalg.norm(
        today.displacement_error[:, :3], axis=-1).max()
    option = table.iloc[1]
    # tension and compression of |P| ~ 150 N against ~8 MN buckling loads: tiny, but not zero
    for column in ("f1_min_change", "peak_displacement_change", "peak_stress_change"):
        assert 0 < abs(option[column]) < 1e-4, column
    # Timoshenko against Euler-Bernoulli, both hermite3: shear and rotary inertia only soften
    # (Timoshenko frequencies lie below Euler-Bernoulli's); the whole-link shear parameter
    # 12 EI/(κ G A ℓ²) ≈ 0.03 bounds the relative change of a bending frequency
    shear = table.iloc[3]
    assert -0.03 < shear["f1_min_change"] < -1e-4
    assert 0 < abs(shear["peak_stress_change"]) < 0.03
    # compliant joints: springs in place of rigid constraints only soften (Courant–Fischer); at
    # the assumed stiffnesses the clamp rotation alone takes 27 % off f1 at the home pose
    # (tests/test_joints.py), so f1 falls by more than 10 % and less than the 2/3 lost by f2
    joints = table.iloc[4]
    assert -0.67 < joints["f1_min_change"] < -0.10
    assert joints["peak_displacement_change"] > 0
    rows = model_variants_context(table)
    assert [r["variant"] for r in rows][:2] == ["default", "geometric_stiffness"]
    assert rows[0]["f1_change"] == "+0.00e+00" and rows[1]["description"]
