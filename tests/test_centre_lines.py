"""The links' deflected centre lines a case dataset can keep (case key
output.centre_line_every), and the robot drawn deformed from them."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from elastokin.io.netcdf import read_dataset
from elastokin.model.config import load_case
from elastokin.solve.run import run

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"
SHORT = ["trajectory.duration=0.02", "integration.time_step=1e-3", "modal.n_instants=2"]


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("lines") / "case.nc"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run(load_case(REFERENCE, [*SHORT, "output.centre_line_every=6"]), path)
    return path


def test_kept_instants_are_every_nth_step_and_the_last(case_file):
    ds = read_dataset(case_file)
    np.testing.assert_allclose(ds["centre_line_time"].values, [0.0, 0.006, 0.012, 0.018, 0.02])
    assert ds["link_deflection"].dims == ("centre_line_time", "limb", "station", "axis")
    assert ds["link_deflection"].attrs["units"] == "m"


def test_the_lines_meet_the_clamp_and_the_platform(case_file):
    """The clamped end does not move; the end at the spherical joint moves with the rigid
    platform, Δp + Δθ × (S_m − B) (small rotation; the tip transfer of paper Eq. (10)); the
    undeformed line runs from the cylinder exit to the joint, on the limb's axis."""
    ds = read_dataset(case_file)
    d = ds["link_deflection"].values
    assert np.abs(d[:, :, 0]).max() == 0.0
    times = ds["centre_line_time"].values
    dp = ds["displacement_error"].sel(time=times).values
    dtheta = ds["rotation_error"].sel(time=times).values
    line = ds["link_centre_line"].values
    arm = line[:, :, -1] - ds["platform_position"].sel(time=times).values[:, None]
    expected = dp[:, None] + np.cross(dtheta[:, None], arm)
    scale = np.abs(d).max()
    np.testing.assert_allclose(d[:, :, -1], expected, atol=1e-9 * scale + 1e-15)
    np.testing.assert_allclose(line[:, :, 0], ds["cylinder_exit"].values, atol=1e-15)
    direction = line[:, :, -1] - line[:, :, 0]
    along = line - line[:, :, :1]
    cross = np.cross(along, direction[:, :, None])
    assert np.abs(cross).max() < 1e-12


def test_off_by_default_and_refused_when_negative():
    from elastokin.errors import ConfigError

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert load_case(REFERENCE).output.centre_line_every == 0
        with pytest.raises(ConfigError, match="centre_line_every"):
            load_case(REFERENCE, ["output.centre_line_every=-1"])


def test_the_deformed_robot_is_drawn_with_its_scale(case_file, tmp_path):
    from elastokin.present.robot import deformed_outline, draw_deformed

    ds = read_dataset(case_file)
    still, moved = deformed_outline(ds, -1, 0.0), deformed_outline(ds, -1, 1.0)
    np.testing.assert_allclose(moved.links - still.links,
                               ds["link_deflection"].isel(centre_line_time=-1).values,
                               rtol=0, atol=1e-15)   # the sum's round-off on ~1 m coordinates
    png, svg = tmp_path / "deformed.png", tmp_path / "deformed.svg"
    draw_deformed(ds, png, svg)
    assert png.stat().st_size > 10_000 and "displacements ×" in svg.read_text()
