"""Summaries of chunks (elastokin.io.summaries): the small datasets of many cases in one file.

Truth: a case's dataset read back from a summary is identical (values, dtypes, coordinates and
their indexes, variable and global attributes with the types netCDF gives them) to the same
dataset written and read alone with the project's writer. That holds for cases whose
dimensions differ in size and for cases whose coordinate values differ.
"""

import netCDF4
import numpy as np
import pytest
import xarray as xr

from elastokin.io.netcdf import global_attributes, read_dataset, write_dataset
from elastokin.io.summaries import SUMMARY_DIM, read_summaries, write_summary


def _case(name: str, n_times: int, end: float, scale: float) -> xr.Dataset:
    """A small dataset shaped like a case's indicators: a frequency history over poses, a
    statistic a limb and scalars, and global attributes of every type a case has."""
    times = np.linspace(0.0, end, n_times)
    return xr.Dataset(
        {"natural_frequency": (("modal_time", "mode"),
                               scale * np.outer(1 + times, [1.0, 2.5, 4.0]),
                               {"units": "Hz", "long_name": "natural frequency"}),
         "stress__max": ("limb", scale * np.array([1.0, 2.0, 3.0, 4.0, 5.0]),
                         {"units": "Pa", "long_name": "maximum stress"}),
         "error__rms": ((), scale * 1e-5, {"units": "m", "long_name": "RMS error"})},
        coords={"modal_time": ("modal_time", times, {"units": "s", "long_name": "time"}),
                "mode": ("mode", np.arange(1, 4), {"long_name": "mode number"}),
                "limb": ("limb", np.array(list("12345"), dtype=object),
                         {"long_name": "limb"})},
        attrs={**global_attributes(f"case {name}", "made by the test"), "case": name, "n_dof": np.int64(171), "platform_mass_kg": np.float64(scale),
               "time_step_s": 2e-4, "n_steps": 5000,
               "damping_frequencies_hz": np.array([103.1, 283.7 * scale]),
               "configuration": "name: x\nmodal:\n  n_instants: 3\n", "store": "indicators"})


@pytest.fixture
def datasets():
    # two lengths of path (5 and 3 poses): two parts; the same length with other pose times;
    # and a case with one more indicator (a model option): a third
    extra = _case("e", 5, 1.0, 5.0)
    extra["shear__max"] = ("limb", np.ones(5), {"units": "Pa", "long_name": "maximum shear"})
    return {"a": _case("a", 5, 1.0, 1.0), "b": _case("b", 3, 0.5, 2.0),
            "c": _case("c", 5, 2.0, 3.0), "d": _case("d", 3, 0.5, 4.0), "e": extra}


def test_each_case_reads_back_as_its_own_file_would(datasets, tmp_path):
    path = write_summary(datasets, tmp_path / "chunk.nc", "a test chunk")
    back = read_summaries([path])
    assert list(back) == ["a", "c", "b", "d", "e"]      # by part, each in its cases' order
    for name, ds in datasets.items():
        alone = read_dataset(write_dataset(ds, tmp_path / f"{name}.nc"))
        xr.testing.assert_identical(back[name], alone)
        assert list(back[name].xindexes) == list(alone.xindexes)
        for key, value in alone.attrs.items():
            assert type(back[name].attrs[key]) is type(value), key
    np.testing.assert_array_equal(back["c"]["modal_time"], np.linspace(0.0, 2.0, 5))


def test_the_first_part_is_the_root_group_and_every_variable_says_its_units(datasets, tmp_path):
    path = write_summary(datasets, tmp_path / "chunk.nc", "a test chunk")
    with netCDF4.Dataset(path) as nc:
        assert list(nc.groups) == ["part2", "part3"]
        assert nc.getncattr("Conventions") == "CF-1.10" and nc.getncattr("title")
        assert list(nc[SUMMARY_DIM][:]) == ["a", "c"]
        assert list(nc["part2"][SUMMARY_DIM][:]) == ["b", "d"]
        assert list(nc["part3"][SUMMARY_DIM][:]) == ["e"] and "shear__max" in nc["part3"].variables
        for group in (nc, nc["part2"], nc["part3"]):
            for name, var in group.variables.items():
                assert "long_name" in var.ncattrs(), name
                if getattr(var.dtype, "kind", "") == "f":           # str: vlen
                    assert "units" in var.ncattrs(), name


def test_several_summaries_read_as_one_mapping(datasets, tmp_path):
    first = write_summary({k: datasets[k] for k in "ab"}, tmp_path / "0.nc", "chunk 0")
    second = write_summary({k: datasets[k] for k in "cd"}, tmp_path / "1.nc", "chunk 1")
    back = read_summaries([first, second])
    assert sorted(back) == ["a", "b", "c", "d"]
    xr.testing.assert_identical(back["d"], read_summaries([second])["d"])
