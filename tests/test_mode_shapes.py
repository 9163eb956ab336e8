"""Mode shapes of the reference robot: M-orthonormal, their kinetic-energy split, the file of
``elastokin modes -o`` and its VTK mesh, the figure and the animation drawn from that file."""

from pathlib import Path

import meshio
import numpy as np
import pytest

from elastokin.cli import main
from elastokin.io.netcdf import read_dataset
from elastokin.model.config import load_case
from elastokin.model.trajectory import rotation_matrix
from elastokin.solve.shapes import modal_analysis, modes_dataset, to_modes_dataset

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"


@pytest.fixture(scope="module")
def case():
    return load_case(REFERENCE)


@pytest.mark.parametrize("elements", [4, 8])      # 171 DOF: dense LAPACK; 351: sparse Lanczos
def test_mode_shapes_are_mass_orthonormal(elements):
    # truth: the eigenvectors of the symmetric pencil (K, M) with M positive definite can be
    # chosen M-orthonormal, Φᵀ M Φ = I, and then Φᵀ K Φ = diag(ω²) (both to round-off)
    case = load_case(REFERENCE, [f"discretization.elements_per_link={elements}"])
    analysis = modal_analysis(case, [0.0, 0.5], 6)
    for k in range(2):
        M, K = (A.to_dense() for A in analysis.assembler.matrices(k))
        phi = analysis.vectors[k]
        assert np.abs(phi.T @ M @ phi - np.eye(6)).max() < 1e-10
        omega2 = (2 * np.pi * analysis.frequency[k]) ** 2
        np.testing.assert_allclose(phi.T @ K @ phi, np.diag(omega2), rtol=1e-9,
                                   atol=1e-9 * omega2.max())


def test_platform_share_is_the_kinetic_energy_split(case):
    # truth: a mode vibrating as φ sin ωt has the kinetic energy ½ ω² φᵀ M_q φ, of which the
    # rigid platform carries ½ ω² (m |Δp|² + Δθᵀ R I_B Rᵀ Δθ); computed here from the case's
    # platform data and the system mass applied link by link (the compiled product kernel),
    # not through the module's own energy split
    times = [0.0, 0.5]
    analysis = modal_analysis(case, times, 5)
    ds = to_modes_dataset(case, analysis)
    platform = case.mechanism.platform
    angles = case.trajectory.parameters["orientation"]
    R = rotation_matrix(np.asarray(angles, float))
    I_world = R @ platform.inertia @ R.T
    for k in range(len(times)):
        phi = analysis.vectors[k]
        omega2 = (2 * np.pi * analysis.frequency[k]) ** 2
        dp, dtheta = phi[:3], phi[3:6]
        platform_energy = 0.5 * omega2 * (platform.mass * (dp**2).sum(axis=0)
                                          + np.einsum("im,ij,jm->m", dtheta, I_world, dtheta))
        Mphi = analysis.assembler.product("M", phi.T, np.full(phi.shape[1], k))
        total_energy = 0.5 * omega2 * np.einsum("mi,im->m", Mphi, phi)
        shares = ds["platform_share"].isel(modal_time=k).values
        np.testing.assert_allclose(shares, platform_energy / total_energy, rtol=1e-10)
        # with the links' shares the whole energy, and none of it missing
        np.testing.assert_allclose(shares + ds["link_share"].isel(modal_time=k).sum("limb"), 1,
                                   rtol=1e-12)
    # the lowest three modes move the platform (most of their energy), the fourth one link pair
    assert (ds["platform_share"].sel(mode=[1, 2, 3]) > 0.8).all()
    assert (ds["platform_share"].sel(mode=4) < 0.01).all()


def test_a_shape_read_back_from_the_file_equals_the_computed_one(case, tmp_path, capsys):
    out = tmp_path / "modes.nc"
    assert main(["modes", str(REFERENCE), "--time", "0", "0.5", "-n", "3", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"-> {out}" in printed
    written = read_dataset(out)
    computed = modes_dataset(case, [0.0, 0.5], 3)
    for name, var in computed.data_vars.items():
        np.testing.assert_allclose(written[name].values, var.values, rtol=1e-12, atol=1e-15,
                                   err_msg=name)
        assert written[name].attrs["units"] and written[name].attrs["long_name"], name
    # the printed table is the file's frequencies
    table = np.array([[float(x) for x in line.split()[1:]]
                      for line in printed.splitlines()[2:5]])
    np.testing.assert_allclose(table, written["natural_frequency"].values.T, atol=5e-4)
    # normalised: the point that moves most moves by one
    deflection = np.linalg.norm(written["link_deflection_shape"].values, axis=-1)
    np.testing.assert_allclose(deflection.max(axis=(2, 3)), 1.0, rtol=1e-12)
    # truth: the spherical joint moves with the rigid platform, Δp + Δθ × (S_m − p) (paper (10))
    arm = written["joint_position"] - written["platform_position"]
    t, r = written["platform_translation_shape"], written["platform_rotation_shape"]
    joint = t.values[:, :, None] + np.cross(r.values[:, :, None], arm.values[:, None])
    np.testing.assert_allclose(written["link_deflection_shape"].isel(station=-1).values, joint,
                               atol=1e-12)
    assert np.abs(written["link_deflection_shape"].isel(station=0)).max() == 0   # clamped
    # the undeformed centre line runs straight from the cylinder exit to the spherical joint
    line = written["link_centre_line"]
    np.testing.assert_allclose(line.isel(station=0), written["cylinder_exit"], atol=1e-15)
    np.testing.assert_allclose(line.isel(station=-1), written["joint_position"], atol=1e-12)


def test_the_vtk_mesh_reads_back_with_its_points_cells_and_shapes(tmp_path, capsys):
    nc, vtu = tmp_path / "modes.nc", tmp_path / "robot.vtu"
    assert main(["modes", str(REFERENCE), "-n", "3", "-o", str(nc), "--vtk", str(vtu)]) == 0
    ds = read_dataset(nc)
    n_l, n_s = ds.sizes["limb"], ds.sizes["station"]
    mesh = meshio.read(vtu)
    # base joints, the links' stations, the platform centre B
    assert mesh.points.shape == (n_l + n_l * n_s + 1, 3)
    cells = {block.type: len(block.data) for block in mesh.cells}
    # a rod per limb, the link segments between stations; the platform as a fan from B
    assert cells == {"line": n_l + n_l * (n_s - 1), "triangle": n_l}
    np.testing.assert_allclose(mesh.points[n_l:-1].reshape(n_l, n_s, 3),
                               ds["link_centre_line"].isel(modal_time=0), atol=1e-12)
    for mode in (1, 2, 3):
        shape = mesh.point_data[f"mode_{mode}"]
        np.testing.assert_allclose(shape[n_l:-1].reshape(n_l, n_s, 3),
                                   ds["link_deflection_shape"].sel(mode=mode)
                                   .isel(modal_time=0), atol=1e-12)
        assert not shape[:n_l].any()
    assert vtu.stat().st_size < 50_000          # small enough to share


def test_the_modes_output_paths_are_checked_before_the_solve(tmp_path, capsys, monkeypatch):
    from elastokin.solve import shapes

    def no_solve(*args, **kwargs):
        raise AssertionError("the modes were computed before the output path was checked")

    monkeypatch.setattr(shapes, "instantaneous_structures", no_solve)
    for argv, message in [
        (["-o", str(tmp_path / "missing" / "modes.nc")], "elastokin: error: -o: the folder"),
        (["--vtk", str(tmp_path / "missing" / "robot.vtu")],
         "elastokin: error: --vtk: the folder"),
        (["--vtk", str(tmp_path / "robot.obj")], "elastokin: error: --vtk: expected a .vtu"),
    ]:
        assert main(["modes", str(REFERENCE), *argv]) == 2
        err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
        assert len(err) == 1 and err[0].startswith(message), err
    assert not any(tmp_path.iterdir())


def test_the_figure_and_the_animation_are_drawn_from_the_file(case, tmp_path):
    from elastokin.io.netcdf import write_dataset
    from elastokin.present.robot import animate_mode, display_amplitude, draw_mode_shapes

    path = tmp_path / "modes.nc"
    write_dataset(modes_dataset(case, [0.0], 4), path)
    ds = read_dataset(path)
    # a tenth of the robot's size (about 1 m), a round number
    assert display_amplitude(ds) == pytest.approx(0.1)
    png, svg = draw_mode_shapes(path, tmp_path / "modes.png", tmp_path / "modes.svg")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    text = svg.read_text()
    for label in ("X (m)", "Y (m)", "Z (m)", "mode 1: 91.8 Hz", "mode 3:",
                  "largest displacement drawn as 100 mm", "reference geometry at t = 0 s"):
        assert label in text, label
    gif = animate_mode(path, tmp_path / "mode1.gif", mode=1, frames=3)
    assert gif.read_bytes()[:6] == b"GIF89a"
    with pytest.raises(ValueError, match="expected a .gif"):
        animate_mode(path, tmp_path / "mode1.avi")
