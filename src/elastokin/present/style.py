"""The look shared by every figure: seaborn style, SI-scaled axes, opaque PNG and SVG files."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.atomic import atomic_write
from ..quantities import pretty_units, si_scale

PALETTE = "colorblind"
"""seaborn palette of categorical lines (every level visible)."""

FIGURE_WIDTH = 10.0
"""Width of every figure, inches: the report shows each at the width of its text, so with one
width for all, one font size in points is one size on the page."""


def scaled(values, units: str) -> tuple[float, str]:
    """Factor and displayed units for data ``values`` in ``units`` (SI prefix from the max)."""
    values = np.asarray(values, float)
    finite = np.abs(values[np.isfinite(values)])
    peak = float(finite.max()) if finite.size else 0.0
    factor, shown = si_scale(peak, units)
    return factor, pretty_units(shown)


def style():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import seaborn as sns

    return sns.axes_style("whitegrid"), sns.plotting_context("paper", font_scale=1.1)


def new_figure(nrows, ncols, size, **kw):
    import matplotlib.pyplot as plt

    return plt.subplots(nrows, ncols, figsize=size, squeeze=False, constrained_layout=True, **kw)


def save(fig, png, svg, dpi: int) -> list[Path]:
    """Write the figure as PNG (and SVG), each atomically (a crash never leaves a partial
    image), :data:`FIGURE_WIDTH` wide at its aspect ratio. Returns the paths written.

    The PNG is opaque RGB (the figures have a white background; without an alpha channel the
    PDF report embeds it without splitting off a mask), drawn once at ``dpi``. The layout the
    constrained-layout engine finds for that drawing is kept for the SVG: the engine works in
    figure fractions, so it would find the same layout again, at the cost of a second pass.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    width, height = fig.get_size_inches()
    fig.set_size_inches(FIGURE_WIDTH, height * FIGURE_WIDTH / width)
    canvas = FigureCanvasAgg(fig)
    screen_dpi = fig.dpi
    fig.set_dpi(dpi)
    try:
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
    finally:
        fig.set_dpi(screen_dpi)
    alpha = rgba[..., 3:].astype(float) / 255.0
    rgb = (rgba[..., :3] * alpha + 255.0 * (1.0 - alpha)).round().astype(np.uint8)
    image = Image.fromarray(rgb, mode="RGB")
    paths = [atomic_write(png, lambda tmp: image.save(tmp, format="png", dpi=(dpi, dpi)))]
    if svg is not None:
        fig.set_layout_engine("none")
        import matplotlib

        # a fixed salt: the SVG's clip-path and marker ids, random otherwise, are then the same
        # from one run to the next, so the same figure is the same file
        with matplotlib.rc_context({"svg.hashsalt": "elastokin"}):
            paths.append(atomic_write(svg, lambda tmp: fig.savefig(tmp, metadata={"Date": None})))
    return paths
