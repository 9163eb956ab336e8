# The robot and its modes: the base case's lowest mode shapes at t = 0 with its undeformed
# geometry (elastokin.solve.shapes, the dataset `elastokin modes -o` writes) and the figure of
# the reference geometry and the first three shapes drawn from that dataset alone
# (elastokin.present.robot), which the report shows beside the model description.
from elastokin.present.robot import MODE_SHAPES_CAPTION

MODES_DATA = "results/modes/base.nc"
MODES_FIGURE = "results/figures/mode_shapes.png"
MODES_TARGETS = [MODES_DATA, MODES_FIGURE, "results/figures/mode_shapes.svg"]


rule modes_base:
    output:
        MODES_DATA,
    log:
        "results/logs/modes_base.log",
    priority: FIXED_CHAPTERS_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        settings=STUDY.base_settings,
        time=[0.0],
        source=SOURCE["solver"],
    script:
        "../scripts/modes.py"


rule figures_mode_shapes:
    input:
        modes=MODES_DATA,
    output:
        png=report(
            MODES_FIGURE,
            caption="../report/figures.rst",
            category="Figures",
            labels={"figure": "mode_shapes"},
        ),
        svg="results/figures/mode_shapes.svg",
    log:
        "results/logs/figures/mode_shapes.log",
    priority: FIXED_CHAPTERS_PRIORITY
    group:
        AGGREGATION
    threads: 1
    params:
        captions={"mode_shapes": rst_text(MODE_SHAPES_CAPTION)},
        source=SOURCE["plotting"],
    script:
        "../scripts/mode_shapes_figure.py"
