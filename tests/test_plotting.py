"""Every figure kind draws from constructed sweep datasets, with units on its axes and a legend
wherever it has several lines, into a PNG and an SVG."""

import pytest
from test_study import fake_case

from elastokin import plotting
from elastokin.study import BASE, Figure, Parameter, Sweep, combine_sweep, indicator_table


def mass_sweep():
    values = (26.28, 36.28, 46.28)
    sweep = Sweep("platform_mass", "zip", (Parameter("platform.mass", "platform_mass", values,
                                                     "kg", "platform mass"),),
                  ("m-26.28", BASE, "m-46.28"))
    return combine_sweep([fake_case(displacement=1e-6 * m, stress=(1e5 * m, 5e4 * m),
                                    f1=4000 / m, f1_slope=5) for m in values], sweep)


def materials_sweep():
    names = ("steel", "aluminium")
    p = Parameter("materials.platform", "platform_material", names, "", "platform material")
    q = Parameter("materials.links", "link_material", names, "", "link material")
    sweep = Sweep("materials", "product", (p, q), ("ss", "sa", BASE, "aa"))
    return combine_sweep([fake_case(displacement=1e-5 * (k + 1), f1=100 - 10 * k)
                          for k in range(4)], sweep)


def pose_sweep():
    return combine_sweep([fake_case(f1_slope=20)], Sweep("pose", "zip", (), (BASE,)))


def spec(kind, ds, **axis):
    dims = [d for d in ("platform_mass", "platform_material", "link_material") if d in ds.dims]
    if not dims:
        return Figure(name=kind, kind=kind, sweep="pose", number=2, title=kind, caption="")
    x = dims[-1]
    hue = dims[0] if len(dims) > 1 else None
    numeric = x == "platform_mass"
    return Figure(name=kind, kind=kind, sweep="s", number=3, title=kind, caption="",
                  axis={"parameter": x, "name": x, "long_name": ds[x].attrs["long_name"],
                        "units": ds[x].attrs.get("units", ""), "scale": 1.0,
                        "numeric": numeric, **axis}, hue=hue)


@pytest.mark.parametrize("kind, make", [
    ("errors_time", pose_sweep), ("stress_time", pose_sweep), ("frequencies_time", pose_sweep),
    ("errors", mass_sweep), ("stress", mass_sweep), ("frequency", mass_sweep),
    ("errors", materials_sweep), ("stress", materials_sweep), ("frequency", materials_sweep),
])
def test_figure_kind_draws_labelled_axes(kind, make, tmp_path):
    ds = make()
    table = indicator_table(ds)
    figure = spec(kind, ds)
    draw = plotting.KINDS[kind]
    fig = draw(ds, figure) if kind.endswith("_time") else draw(table, figure, ds)
    for ax in fig.axes:
        if not ax.has_data():
            continue
        label = ax.get_ylabel()
        assert "(" in label and ")" in label, f"{kind}: y label without units: {label!r}"
        n_lines = len([ln for ln in ax.get_lines() if ln.get_label()[:1] != "_"])
        if n_lines > 1 or len(ax.containers) > 1:  # several lines or bar groups
            # a legend in this panel, or one shared by the panels of the figure
            assert ax.get_legend() is not None or any(a.get_legend() for a in fig.axes), \
                f"{kind}: several lines, no legend"
    assert any(ax.get_xlabel() for ax in fig.axes)
    png, svg = tmp_path / "f.png", tmp_path / "f.svg"
    plotting.draw_figure(figure, ds, table, png, svg)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in svg.read_bytes()[:2000]
