"""The look shared by every figure: seaborn's whitegrid style in its paper context, its
colorblind palette, SI-scaled axes, opaque PNG and SVG files.

The style and the palette are seaborn's values, kept here as data (:data:`THEME_RC`,
:data:`COLORBLIND`; the tests check them against seaborn's own), so a figure that draws
with matplotlib alone does not import seaborn and, with it, ``scipy.stats``: about 0.8 s of
every figure job. Seaborn draws the sweeps' statistical plots (:mod:`.figures`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.atomic import atomic_write
from ..quantities import pretty_units, si_scale

COLORBLIND = ("#0173B2", "#DE8F05", "#029E73", "#D55E00", "#CC78BC", "#CA9161", "#FBAFE4",
              "#949494", "#ECE133", "#56B4E9")
"""seaborn's ``colorblind`` palette (``seaborn.palettes.SEABORN_PALETTES``): the colours of
categorical lines, every level visible."""

_WHITEGRID = {
    "figure.facecolor": "white", "axes.facecolor": "white", "axes.edgecolor": ".8",
    "axes.labelcolor": ".15", "text.color": ".15", "xtick.color": ".15", "ytick.color": ".15",
    "axes.grid": True, "axes.axisbelow": True, "grid.color": ".8", "grid.linestyle": "-",
    "xtick.direction": "out", "ytick.direction": "out",
    "xtick.top": False, "xtick.bottom": False, "ytick.left": False, "ytick.right": False,
    "axes.spines.left": True, "axes.spines.bottom": True, "axes.spines.right": True,
    "axes.spines.top": True,
    "font.family": ["sans-serif"],
    "font.sans-serif": ["Arial", "DejaVu Sans", "Liberation Sans", "Bitstream Vera Sans",
                        "sans-serif"],
    "lines.solid_capstyle": "round", "patch.edgecolor": "w", "patch.force_edgecolor": True,
}
"""seaborn's ``axes_style("whitegrid")`` without its default colormap (``image.cmap``
"rocket" exists only where seaborn is imported; every image here names its colormap)."""

_NOTEBOOK_LINES = {
    "axes.linewidth": 1.25, "grid.linewidth": 1, "lines.linewidth": 1.5,
    "lines.markersize": 6, "patch.linewidth": 1,
    "xtick.major.width": 1.25, "ytick.major.width": 1.25,
    "xtick.minor.width": 1, "ytick.minor.width": 1,
    "xtick.major.size": 6, "ytick.major.size": 6, "xtick.minor.size": 4, "ytick.minor.size": 4,
}
_NOTEBOOK_FONTS = {
    "font.size": 12, "axes.labelsize": 12, "axes.titlesize": 12,
    "xtick.labelsize": 11, "ytick.labelsize": 11,
    "legend.fontsize": 11, "legend.title_fontsize": 12,
}
PAPER_SCALE = 0.8
"""seaborn's "paper" context: its "notebook" sizes (above) times 0.8."""
FONT_SCALE = 1.1
"""The fonts' further scale."""

THEME_RC = {
    **_WHITEGRID,
    **{key: size * PAPER_SCALE for key, size in _NOTEBOOK_LINES.items()},
    # in seaborn's order of products, so the sizes are its values to the last bit
    **{key: size * PAPER_SCALE * FONT_SCALE for key, size in _NOTEBOOK_FONTS.items()},
}
"""matplotlib rcParams of every figure: seaborn's ``axes_style("whitegrid")`` and
``plotting_context("paper", font_scale=1.1)``."""

FIGURE_WIDTH = 10.0
"""Width of every figure, inches: the report shows each at the width of its text, so with one
width for all, one font size in points is one size on the page."""


def palette(n_colors: int) -> list[tuple[float, float, float]]:
    """``n_colors`` colours of :data:`COLORBLIND`, RGB in [0, 1], cycled past its ten (as
    ``seaborn.color_palette("colorblind", n_colors)``)."""
    from matplotlib.colors import to_rgb

    return [to_rgb(COLORBLIND[i % len(COLORBLIND)]) for i in range(n_colors)]


def scaled(values, units: str) -> tuple[float, str]:
    """Factor and displayed units for data ``values`` in ``units`` (SI prefix from the max)."""
    values = np.asarray(values, float)
    finite = np.abs(values[np.isfinite(values)])
    peak = float(finite.max()) if finite.size else 0.0
    factor, shown = si_scale(peak, units)
    return factor, pretty_units(shown)


def theme():
    """The figures' look for a ``with`` block: :data:`THEME_RC` on matplotlib's Agg backend,
    every rcParam restored on leaving."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    return matplotlib.rc_context(THEME_RC)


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
