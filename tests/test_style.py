"""The figures' look is seaborn's, kept as data: its whitegrid style in the paper context with
fonts at 1.1, and its colorblind palette. The truth is seaborn itself (0.13: ``axes_style``,
``plotting_context``, ``color_palette``). A figure drawn with matplotlib alone must not need
seaborn, so only the module of the sweeps' statistical plots imports it."""

import ast
import subprocess
import sys

import matplotlib
import pytest

from elastokin import imports
from elastokin.present.style import COLORBLIND, THEME_RC, palette, theme

sns = pytest.importorskip("seaborn")


def test_the_theme_is_seaborns_whitegrid_in_the_paper_context():
    expected = {**sns.axes_style("whitegrid"), **sns.plotting_context("paper", font_scale=1.1)}
    # seaborn's default colormap exists only where seaborn is imported; no figure uses it
    del expected["image.cmap"]
    assert THEME_RC == expected
    # equal to the last bit, not only to ==: the sizes are seaborn's products
    for key, value in THEME_RC.items():
        assert repr(value) == repr(expected[key]), key


@pytest.mark.parametrize("n_colors", [1, 4, 10, 13])
def test_the_palette_is_seaborns_colorblind_cycled_past_ten(n_colors):
    assert palette(n_colors) == list(sns.color_palette("colorblind", n_colors))
    assert list(COLORBLIND) == sns.palettes.SEABORN_PALETTES["colorblind"]


def _without_backend(rc) -> dict:
    return {k: v for k, v in rc.items() if not k.startswith("backend")}


def test_the_theme_holds_in_its_block_and_restores_every_rcparam():
    with theme():                       # the backend is chosen for good: figures are files
        pass
    before = _without_backend(matplotlib.rcParams)
    with theme():
        assert matplotlib.rcParams["axes.edgecolor"] == ".8"
        assert matplotlib.rcParams["font.size"] == THEME_RC["font.size"]
        matplotlib.rcParams["lines.linewidth"] = 7.0        # a figure's own change, undone too
    assert _without_backend(matplotlib.rcParams) == before
    assert matplotlib.get_backend().lower() == "agg"


def _imports_seaborn(path) -> bool:
    tree = ast.parse(path.read_text())
    for node in imports.statements(tree):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                 else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        if any(name.split(".")[0] == "seaborn" for name in names):
            return True
    return False


def test_only_the_sweep_figures_import_seaborn():
    importers = sorted(name for name, path in imports.modules().items()
                       if _imports_seaborn(path))
    assert importers == ["elastokin.present.figures"]


def test_a_figure_drawn_with_matplotlib_alone_loads_no_seaborn(tmp_path):
    code = (
        "import sys\n"
        "from elastokin.present import optimisation_figures, robot, sensitivity_figures\n"
        "from elastokin.present import validation_figures, workspace_figures\n"
        "from elastokin.present.style import new_figure, palette, save, theme\n"
        "with theme():\n"
        "    fig, axes = new_figure(1, 1, (4, 3))\n"
        "    axes[0, 0].plot([0, 1], [1, 0], color=palette(2)[1], label='line')\n"
        "    axes[0, 0].set_xlabel('time (s)'); axes[0, 0].legend()\n"
        f"    save(fig, {str(tmp_path / 'f.png')!r}, {str(tmp_path / 'f.svg')!r}, 50)\n"
        "print('seaborn' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["False"]
    assert (tmp_path / "f.png").stat().st_size > 0 and (tmp_path / "f.svg").stat().st_size > 0
