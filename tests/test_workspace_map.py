"""Workspace maps: each pose of the map is the single-pose analysis at that pose, the platform
stiffness is symmetric positive definite and the inverse of the compliance, and poses outside
the workspace are masked with their reason, never an error.

Truths: the constant-pose case of the same pose analysed on its own (the path that
``elastokin modes`` and the OpenSees cross-check use); K_p C_p = I; the compliance is the
platform displacement under unit platform loads, solved on the full system K_q.
"""

import numpy as np
import pytest

import elastokin
from elastokin.solve import case as solver
from elastokin.solve.workspace import MASK_REASONS, workspace_map
from elastokin.validation.poses import case_with_pose

REFERENCE = "config/reference.yaml"


@pytest.fixture(scope="module")
def reference():
    return elastokin.load_case(REFERENCE)


@pytest.fixture(scope="module")
def small_map(reference):
    x = np.array([0.90, 0.92, 0.94])
    y = np.array([-0.17, -0.15, -0.13])
    return workspace_map(reference, x, y, n_modes=4)


def test_every_pose_of_a_small_map_inside_the_workspace_is_analysed(small_map):
    assert (small_map.mask == 0).all()
    assert np.isfinite(small_map.natural_frequency).all()


def test_stiffness_is_symmetric_positive_definite_and_inverts_the_compliance(small_map):
    K = small_map.stiffness.values.reshape(-1, 6, 6)
    C = small_map.compliance.values.reshape(-1, 6, 6)
    for k in range(len(K)):
        scale = np.abs(K[k]).max()
        assert np.abs(K[k] - K[k].T).max() <= 1e-9 * scale
        assert np.linalg.eigvalsh(K[k]).min() > 0
        # K_p C_p = I: the blocks mix N/m and N m/rad, so compare with the identity entrywise
        assert np.abs(K[k] @ C[k] - np.eye(6)).max() < 1e-8


def test_a_pose_of_the_map_equals_the_single_pose_analysis(small_map, reference):
    i, j = 2, 0
    position = [float(small_map.x[i]), float(small_map.y[j]), float(small_map.z[i, j])]
    orientation = reference.trajectory.parameters["orientation"]
    d = reference.discretization
    case = case_with_pose(position, orientation, reference.mechanism.section.radius,
                          d.element, d.elements_per_link, config=REFERENCE)
    poses = solver.nominal_motion(case, np.array([0.0]))
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    f = solver.frequencies_at(asm, [0], 4, np.array([0.0]))[0]
    np.testing.assert_allclose(small_map.natural_frequency[i, j].values, f, rtol=1e-10)
    _, K = asm.banded_matrices(0)
    u = K.solve(asm.load(0))
    h0 = np.concatenate([small_map.static_displacement[i, j].values,
                         small_map.static_rotation[i, j].values])
    np.testing.assert_allclose(h0, u[:6], rtol=1e-9, atol=1e-12 * np.abs(u[:6]).max())
    # the compliance: the platform's displacement under unit platform loads, on the full K_q
    unit = np.zeros((asm.n_dof, 6))
    unit[:6] = np.eye(6)
    columns = np.stack([K.solve(unit[:, c])[:6] for c in range(6)], axis=1)
    np.testing.assert_allclose(small_map.compliance[i, j].values, columns,
                               rtol=1e-8, atol=1e-8 * np.abs(columns).max())


def test_poses_outside_the_workspace_are_masked_with_their_reason(reference):
    x = np.linspace(0.5, 1.5, 6)              # limbs from far too short to far too long
    ds = workspace_map(reference, x, np.array([-0.15]), n_modes=2)
    mask = ds.mask.values.ravel()
    assert (mask == 1).any() and (mask == 0).any()
    assert MASK_REASONS[1] == "outside the stroke"
    assert np.isnan(ds.natural_frequency.values[mask != 0]).all()
    assert np.isfinite(ds.natural_frequency.values[mask == 0]).all()


def test_every_variable_of_the_map_has_units_and_a_long_name(small_map):
    for name, da in small_map.variables.items():
        assert "long_name" in da.attrs, name
        if name in ("stiffness", "compliance", "min_stiffness_eigenvalue"):
            # blocks of different units, which no udunits string holds: said in words
            assert "units" not in da.attrs and "units" in da.attrs["comment"], name
        elif da.dtype.kind == "f":
            assert "units" in da.attrs, name


def test_a_map_at_another_orientation_is_the_single_pose_analysis_there(reference):
    """The map's orientation option (workspace_map.orientation): the platform tilted by 0.1 rad
    about X; a pose of that map equals the constant-pose case at that pose and orientation,
    and the tilt changes the structure (another first frequency than the untilted map's)."""
    orientation = (0.1, 0.0, np.pi / 2)
    x, y = np.array([0.92]), np.array([-0.15])
    tilted = workspace_map(reference, x, y, orientation, n_modes=2)
    level = workspace_map(reference, x, y, n_modes=2)
    np.testing.assert_allclose(tilted.attrs["orientation_rad"], orientation)
    assert tilted.mask.item() == 0
    position = (0.92, -0.15, float(tilted.z.item()))
    d = reference.discretization
    single = case_with_pose(position, orientation, reference.mechanism.section.radius,
                            d.element, d.elements_per_link, config=REFERENCE)
    poses = solver.nominal_motion(single, np.array([0.0]))
    assembler = solver.build_assembler(single, poses, solver.limb_kinematics(single, poses)[0])
    f = solver.frequencies_at(assembler, [0], 2, np.array([0.0]))[0]
    np.testing.assert_allclose(tilted.natural_frequency.values.ravel(), f, rtol=1e-10)
    assert abs(tilted.natural_frequency.values.ravel()[0]
               / level.natural_frequency.values.ravel()[0] - 1) > 1e-4


def test_the_study_passes_the_orientation_to_the_map():
    from pathlib import Path

    from elastokin.model.settings import read_settings
    from elastokin.study.spec import build_study

    root = Path(__file__).parents[1]
    config = read_settings(root / "config" / "tiny.yaml")
    config["workspace_map"] = {"x": {"range": [0.9, 0.94], "n": 2},
                               "y": {"range": [-0.17, -0.13], "n": 2},
                               "orientation": [0.1, 0.0, 1.5707963267948966]}
    study = build_study(config, root / "config")
    assert study.workspace["orientation"] == [0.1, 0.0, 1.5707963267948966]


@pytest.mark.parametrize("x_range, why", [
    ([880.0, 960.0], "outside the stroke"),        # the grid in millimetres
    ([5.0, 6.0], "outside the stroke"),            # beside the robot
])
def test_a_study_whose_map_reaches_no_pose_is_refused_before_any_job(x_range, why):
    from pathlib import Path

    from elastokin.errors import ConfigError
    from elastokin.model.settings import read_settings
    from elastokin.study.spec import build_study

    root = Path(__file__).parents[1]
    config = read_settings(root / "config" / "tiny.yaml")
    config["workspace_map"] = {"x": {"range": x_range, "n": 3},
                               "y": {"range": [-0.19, -0.11], "n": 3}}
    with pytest.raises(ConfigError) as info:
        build_study(config, root / "config")
    message = str(info.value)
    assert message.startswith("workspace_map: none of its 9 poses")
    assert f"(9 {why})" in message
    config["workspace_map"]["x"]["range"] = [0.88, x_range[0]]    # one row in reach: a map
    assert build_study(config, root / "config").workspace is not None


def test_a_map_of_a_horizontal_revolute_axis_names_the_key(reference):
    from dataclasses import replace

    from elastokin.errors import ConfigError
    from elastokin.model.grid import grid_poses

    limbs = list(reference.mechanism.limbs)
    limbs[0] = replace(limbs[0], revolute_axis=np.array([1.0, 0.0, 0.0]))
    case = replace(reference, mechanism=replace(reference.mechanism, limbs=tuple(limbs)))
    with pytest.raises(ConfigError, match=r"^mechanism\.limbs\.0\.revolute_axis: .* z component"):
        grid_poses(case, [0.9], [-0.15])
