"""Bad input is part of the interface: each invalid configuration fails with its own one-line
message naming the key, the value and what was expected, exits non-zero and writes nothing."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from elastokin.cli import main

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"

# (overrides of the reference case, a fragment the message must contain)
BAD = {
    "unknown top-level key": (["sectoin.radius=0.02"], "unknown key 'sectoin'"),
    "unknown nested key": (["section.radus=0.02"], "section: unknown key 'radus'"),
    "negative radius": (["section.radius=-0.01"], "section.radius: expected a number > 0, got -0.01"),
    "radius not a number": (["section.radius=big"], "section.radius: expected number, got 'big'"),
    "unknown material": (["materials.links=unobtanium"],
                         "materials.links: unknown material 'unobtanium'; expected one of:"),
    "unknown element": (["discretization.element=hermite7"],
                        ("discretization.element: expected one of 'hermite5', 'hermite3', got "
                         "'hermite7'")),
    "no elements": (["discretization.elements_per_link=0"],
                    "discretization.elements_per_link: expected a number >= 1, got 0"),
    "fractional element count": (["discretization.elements_per_link=2.5"],
                                 "discretization.elements_per_link: expected integer, got 2.5"),
    "step not dividing duration": (["integration.time_step=0.3"],
                                   "integration.time_step: expected a step that divides"),
    "unstable Newmark": (["integration.beta=0.1"], "integration.beta: expected >= gamma/2"),
    "gamma below one half": (["integration.gamma=0.4"],
                             "integration.gamma: expected a number >= 0.5, got 0.4"),
    "trajectory block missing": (["trajectory.kind=quintic"], "trajectory.quintic: missing"),
    "stroke limits reversed": (["mechanism.max_length=0.8"],
                               "mechanism.max_length: expected more than min_length"),
    "shear coefficient zero": (["model.shear_coefficient=0"],
                               "model.shear_coefficient: expected a number > 0, got 0"),
    "shear coefficient misspelt": (["model.shear_coefficient=cowpr"],
                                   "model.shear_coefficient: expected 'cowper', got 'cowpr'"),
    "unknown reference material": (["platform.reference_material=unobtanium"],
                                   "platform.reference_material: unknown material 'unobtanium'"),
    "gravity of two components": (["gravity=[0, -9.81]"],
                                  "gravity: expected a list of at least 3 items"),
    "damping frequencies decreasing": (["damping.frequencies=[50, 10]"],
                                       "damping.frequencies: expected two increasing"),
    "damping frequencies word": (["damping.frequencies=lowest"],
                                 "damping.frequencies: expected 'auto' or a list of two"),
    "too many modal instants": (["modal.n_instants=100000"],
                                "modal.n_instants: expected at most the 5001 time instants"),
    "initial state unknown": (["integration.initial_state=moving"],
                              "integration.initial_state: expected one of 'static', 'rest'"),
    "stress formula unknown": (["stress.formula=tresca"], "stress.formula: expected one of"),
    "inertia not positive definite": (["platform.inertia_per_mass=[[1,0,0],[0,-1,0],[0,0,1]]"],
                                      "platform.inertia_per_mass: expected a symmetric positive"),
    "revolute joint without axis": (["mechanism.limbs.0.revolute_axis=null"],
                                    "mechanism.limbs.0.revolute_axis: expected array, got None"),
    "limb index out of range": (["mechanism.limbs.7.base_point=[0, 0, 0]"],
                                "--set mechanism.limbs.7: expected a list index in 0..4, got '7'"),
    "malformed override": (["section.radius"], "--set: expected dotted.key=value"),
    "pose outside the stroke": (["trajectory.circle.center=[1.5, -0.15, 0.0]"],
                                "outside the stroke"),
    "pose off the RPS plane": (["trajectory.circle.center=[0.92, -0.15, 0.01]"],
                               "limb 1 at t = 0"),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_configuration_fails_cleanly(name, tmp_path, capsys):
    overrides, fragment = BAD[name]
    out = tmp_path / "case.nc"
    args = ["run", str(REFERENCE), "-o", str(out)]
    for o in overrides:
        args += ["--set", o]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("elastokin: error: ") and "\n" not in err, err
    assert fragment in err, err
    assert list(tmp_path.iterdir()) == [], "no output, not even a temporary file"


def test_messages_are_distinct(tmp_path, capsys):
    messages = set()
    for overrides, _ in BAD.values():
        args = ["modes", str(REFERENCE)]
        for o in overrides:
            args += ["--set", o]
        main(args)
        messages.add(capsys.readouterr().err)
    assert len(messages) == len(BAD)


def test_missing_file_and_invalid_yaml(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "x.nc")]) == 2
    assert "does not exist" in capsys.readouterr().err
    broken = tmp_path / "broken.yaml"
    broken.write_text("section: {radius: [0.02\n")
    assert main(["run", str(broken), "-o", str(tmp_path / "x.nc")]) == 2
    assert "is not valid YAML at line" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.yaml"]


def test_existing_output_is_not_lost_on_failure(tmp_path):
    # a failed run must not touch what an earlier run computed
    out = tmp_path / "case.nc"
    out.write_bytes(b"earlier result")
    assert main(["run", str(REFERENCE), "-o", str(out), "--set", "section.radius=-1"]) == 2
    assert out.read_bytes() == b"earlier result"


def test_command_line_exit_status(tmp_path):
    cfg = yaml.safe_load(REFERENCE.read_text())
    cfg["section"]["radius"] = 0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    proc = subprocess.run([sys.executable, "-m", "elastokin.cli", "run", str(bad), "-o",
                           str(tmp_path / "o.nc")], capture_output=True, text=True, check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "elastokin: error: section.radius: expected a number > 0, got 0"
    assert not (tmp_path / "o.nc").exists()


def test_an_unreadable_dataset_is_one_clear_error(tmp_path):
    """A truncated, damaged or foreign file where a dataset should be (a case file cut short
    by a full disk, a file copied by hand) is an elastokin error naming the path, not
    netCDF's bare ``OSError: [Errno -101] NetCDF: HDF error`` — and a damaged array is never
    read as other numbers (HDF5's Fletcher-32 checksum of each chunk)."""
    from elastokin.errors import ElastokinError, InputFileError
    from elastokin.io.netcdf import read_dataset

    good = tmp_path / "case.nc"
    assert main(["run", str(REFERENCE), "-q", "--set", "trajectory.duration=0.01",
                 "-o", str(good)]) == 0
    data = good.read_bytes()
    # a case file is uncompressed: the stress history's bytes are in it as they are in memory
    stress = read_dataset(good)["equivalent_stress"].values.tobytes()
    at = data.find(stress[:256])
    assert at > 0
    damaged = bytearray(data)
    damaged[at + 64: at + 72] = bytes(8)          # one value of the array zeroed
    files = {"truncated.nc": data[: len(data) // 2], "damaged.nc": bytes(damaged),
             "text.nc": b"not a dataset\n"}
    for name, content in files.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(InputFileError, match=f"{name}: expected a readable netCDF dataset, "
                           r"got an unreadable file \(NetCDF: .*\); delete it"):
            read_dataset(tmp_path / name)
    with pytest.raises(InputFileError, match="missing.nc: expected a netCDF dataset, but the "
                       "file does not exist"):
        read_dataset(tmp_path / "missing.nc")
    with pytest.raises(InputFileError, match="it is not a regular file"):
        read_dataset(tmp_path)
    with pytest.raises(InputFileError, match="expected a netCDF group 'nope'"):
        read_dataset(good, group="nope")
    assert issubclass(InputFileError, ElastokinError) and read_dataset(good).sizes["time"] == 51


def test_the_python_api_refuses_bad_arguments_before_the_work(tmp_path):
    import elastokin
    from elastokin.errors import ConfigError, OutputPathError

    # a string is not a list of overrides: it was read character by character ("got 'p'")
    with pytest.raises(ConfigError, match=r"^overrides: expected a list of 'dotted.key=value' "
                       r"strings, got 'platform.mass=30' \(str\)$"):
        elastokin.load_case(REFERENCE, "platform.mass=30")
    with pytest.raises(ConfigError, match=r"got 3 \(int\)$"):
        elastokin.load_case(REFERENCE, ["platform.mass=30", 3])
    # an output that cannot take the file is refused before the simulation, as on the
    # command line (it ended in an IsADirectoryError after the work)
    with pytest.raises(OutputPathError, match="^output: .* is a directory"):
        elastokin.run(REFERENCE, tmp_path)
    with pytest.raises(OutputPathError, match="is the configuration file itself"):
        elastokin.run(REFERENCE, REFERENCE)


def test_netcdf_errors_reported_as_attribute_errors_are_unreadable_files(tmp_path, monkeypatch):
    # netCDF4 raises a damaged attribute ("NetCDF: Can't open HDF5 attribute", seen with 4 of
    # 137 damaged places of a case file) as an AttributeError; any other AttributeError is
    # a bug to show, not a file to blame
    import xarray as xr

    from elastokin.errors import InputFileError
    from elastokin.io.netcdf import read_dataset

    path = tmp_path / "case.nc"
    path.write_bytes(b"placeholder")
    for message, expected in (("NetCDF: Can't open HDF5 attribute", InputFileError),
                              ("'NoneType' object has no attribute 'x'", AttributeError)):
        def fail(*args, message=message, **kwargs):
            raise AttributeError(message)
        monkeypatch.setattr(xr, "open_dataset", fail)
        with pytest.raises(expected) as info:
            read_dataset(path)
        assert (info.type is InputFileError) == (expected is InputFileError)
        assert message in str(info.value)
