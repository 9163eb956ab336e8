"""The command line as a user runs it: a case to netCDF, and the modes table."""

import subprocess
import sys
from pathlib import Path

import numpy as np

from elastokin.cli import main
from elastokin.io.netcdf import read_dataset

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"
SHORT = ["--set", "trajectory.duration=0.02", "--set", "integration.time_step=1e-3",
         "--set", "modal.n_instants=2"]


def test_run_writes_a_traceable_dataset(tmp_path, capsys):
    out = tmp_path / "sub" / "case.nc"
    out.parent.mkdir()          # a missing folder is refused (tests/test_hostile_input.py)
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT,
                 "--set", "section.radius=0.002"]) == 0
    assert "reference: 20 steps" in capsys.readouterr().out
    ds = read_dataset(out)
    assert ds.sizes["time"] == 21 and ds.sizes["modal_time"] == 2
    assert ds.attrs["link_radius_m"] == 0.002
    assert "radius: 0.002" in ds.attrs["configuration"]
    assert sorted(p.name for p in out.parent.iterdir()) == ["case.nc"]
    # the 2 mm section: 100x smaller bending stiffness, so much lower frequencies than 92 Hz
    assert float(ds.natural_frequency[0, 0]) < 20


def test_run_gives_the_same_dataset_on_one_thread_and_on_two(tmp_path):
    # --threads 2 reduces each block of steps on a second thread (1 s: three blocks of
    # 2,048 instants): the same numbers
    ds = {}
    for threads in ("1", "2"):
        out = tmp_path / f"case{threads}.nc"
        assert main(["run", str(REFERENCE), "-o", str(out), "-q", "--threads", threads,
                     "--set", "modal.n_instants=2"]) == 0
        ds[threads] = read_dataset(out)
    for name, values in ds["1"].data_vars.items():
        np.testing.assert_array_equal(ds["2"][name].values, values.values, err_msg=name)


def test_run_refuses_a_thread_count_below_one(tmp_path, capsys):
    out = tmp_path / "case.nc"
    proc = subprocess.run([sys.executable, "-m", "elastokin", "run", str(REFERENCE), "-o",
                           str(out), "--threads", "0"], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 2
    assert "--threads: expected a whole number of at least 1, got '0'" in proc.stderr
    assert not out.exists()


def test_modes_prints_a_table(capsys):
    assert main(["modes", str(REFERENCE), "--time", "0", "0.5", "-n", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("natural frequencies of 'reference', Hz (171 DOF)")
    assert len(lines) == 2 + 3
    f = np.array([[float(x) for x in line.split()[1:]] for line in lines[2:]])
    assert f.shape == (3, 2) and np.all(f > 0) and np.all(np.diff(f, axis=0) > 0)
    assert abs(f[0, 0] - 91.82) < 0.05


def test_modes_refuses_a_time_outside_the_trajectory(capsys):
    assert main(["modes", str(REFERENCE), "--time", "2.5"]) == 2
    assert "--time: expected instants in [0, 1] s, got 2.5" in capsys.readouterr().err


def test_console_script_is_installed():
    proc = subprocess.run([sys.executable, "-m", "elastokin.cli", "--version"],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0 and proc.stdout.startswith("elastokin ")


def test_literal_two_millimetre_section_is_flagged(tmp_path, capsys):
    # the paper's printed area (4π mm², r = 2 mm) sags the platform by more than a link length:
    # the run completes but says the linear model is void there
    out = tmp_path / "thin.nc"
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT, "--set",
                 "section.radius=0.002"]) == 0
    err = capsys.readouterr().err
    assert "elastokin: warning: small-deformation assumption violated" in err
    assert "small-deformation" in read_dataset(out).attrs["model_warnings"]


def test_user_defined_material(tmp_path):
    # a material defined in the configuration: titanium Ti-6Al-4V (ASM handbook values)
    titanium = ("materials.custom={ti64: {density: 4430.0, youngs_modulus: 1.138e+11, "
                "shear_modulus: 4.4e+10, poisson_ratio: 0.342, source: ASM}}")
    out = tmp_path / "ti.nc"
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT, "--set", titanium,
                 "--set", "materials.links=ti64"]) == 0
    ds = read_dataset(out)
    assert ds.attrs["link_material"] == "ti64"
    steel = read_dataset_of(tmp_path)
    # softer links lower the first frequency
    assert float(ds.natural_frequency[0, 0]) < float(steel.natural_frequency[0, 0])


def read_dataset_of(tmp_path):
    out = tmp_path / "steel.nc"
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT]) == 0
    return read_dataset(out)


def test_python_dash_m_elastokin_is_the_command_line():
    proc = subprocess.run([sys.executable, "-m", "elastokin", "--version"], capture_output=True,
                          text=True, check=False)
    assert proc.returncode == 0 and proc.stdout.strip() == "elastokin 0.1.0"


PHASES = ("kinematics and structure", "modes at",
          "integration, energy balance, strains and stresses", "writing")


def test_verbose_reports_every_phase_and_quiet_only_warnings(tmp_path, capsys):
    """-v: each phase of the case on stderr with its time, also off a terminal (here: pytest's
    captured streams); default off a terminal: no phase lines; -q: no result line either."""
    out = tmp_path / "case.nc"
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT, "-v"]) == 0
    err = capsys.readouterr().err
    for name in PHASES:
        assert f"elastokin: reference: {name}" in err, name
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT]) == 0
    captured = capsys.readouterr()
    assert not any(name in captured.err for name in PHASES)
    assert "reference: 20 steps" in captured.out
    assert main(["run", str(REFERENCE), "-o", str(out), *SHORT, "-q"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and "steps" not in captured.err


def test_the_library_does_not_print(capsys):
    """A case simulated from Python writes nothing to stdout or stderr: the phases go to the
    logger 'elastokin', which has no handler unless the application adds one."""
    import logging
    import warnings

    from elastokin.model.config import load_case
    from elastokin.solve.run import run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(REFERENCE, [s for s in SHORT if s != "--set"])
    records = []
    handler = logging.Handler()
    handler.emit = records.append
    logger = logging.getLogger("elastokin")
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        run(case)
    finally:
        logger.removeHandler(handler)
        logger.setLevel(logging.NOTSET)
    assert capsys.readouterr() == ("", "")
    assert any("integration" in r.getMessage() for r in records)


def test_help_shows_examples():
    for command in ("run", "modes"):
        text = subprocess.run([sys.executable, "-m", "elastokin", command, "--help"],
                              capture_output=True, text=True, check=True).stdout
        assert "examples:" in text and f"elastokin {command} config/reference.yaml" in text
