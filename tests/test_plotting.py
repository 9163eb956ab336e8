"""Every figure kind draws from constructed sweep datasets, with units on its axes and a legend
wherever it has several lines, into a PNG and an SVG."""

import pytest
from test_study import fake_case

from elastokin.present import figures as plotting
from elastokin.study.figures import Figure
from elastokin.study.indicators import indicator_table
from elastokin.study.spec import BASE, Parameter, Sweep
from elastokin.study.sweeps import combine_sweep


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


def test_figures_of_one_sweep_in_one_call_are_opaque_images(tmp_path):
    """draw_figures draws every figure of a sweep from one read of its data, each into its own
    PNG (RGB, white background: nothing for the PDF to split off) and SVG."""
    from PIL import Image

    ds = mass_sweep()
    table = indicator_table(ds)
    specs = [spec(kind, ds) for kind in ("errors", "stress", "frequency")]
    pngs = [tmp_path / f"{s.kind}.png" for s in specs]
    svgs = [tmp_path / f"{s.kind}.svg" for s in specs]
    written = plotting.draw_figures(specs, ds, table, pngs, svgs)
    assert sorted(written) == sorted(pngs + svgs)
    for png in pngs:
        with Image.open(png) as image:
            assert image.mode == "RGB"
            corner = image.getpixel((0, 0))
        assert corner == (255, 255, 255)


def test_figures_need_one_path_per_figure(tmp_path):
    ds = mass_sweep()
    specs = [spec("errors", ds), spec("stress", ds)]
    with pytest.raises(ValueError, match="one PNG .* per figure \\(2\\), got 1 PNG"):
        plotting.draw_figures(specs, ds, indicator_table(ds), [tmp_path / "a.png"])
    assert not (tmp_path / "a.png").exists()
