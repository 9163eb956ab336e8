# The report's validation chapter: elastokin against OpenSeesPy at fixed poses
# (frequencies, statics, matrices, a transient), the mesh and time-step convergence studies and
# the energy and equation balances of every case, each with its tolerance and verdict
# (validation/crosscheck.py), and their figures (elastokin.plotting). The sizes of the studies
# are the study's `report.validation` (config/README.md).
import hashlib

from elastokin.plotting import VALIDATION_FIGURES


def validation_source():
    """SHA-256 of validation/*.py: a change to the cross-check reruns the validation targets."""
    h = hashlib.sha256()
    for path in sorted((Path(workflow.basedir) / "validation").glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


VALIDATION = STUDY.report.get("validation") or {}
VALIDATION_SOURCE = validation_source()
VALIDATION_DATA = {
    "opensees": "results/validation/opensees.nc",
    "mesh": "results/validation/mesh_convergence.nc",
    "time_step": "results/validation/time_step_convergence.nc",
    "balances": "results/validation/balances.nc",
}
VALIDATION_TARGETS = [
    *VALIDATION_DATA.values(),
    *expand(
        "results/validation/{name}.{ext}", name=VALIDATION_FIGURES, ext=("png", "svg")
    ),
]


def validation_figure_inputs(wildcards):
    """The figure's dataset; the energy balance figure also reads the balances' tolerance."""
    source = VALIDATION_FIGURES[wildcards.vfigure]["source"]
    if source == "base_case":
        return {"dataset": case_path(ek.BASE), "balances": VALIDATION_DATA["balances"]}
    return {"dataset": VALIDATION_DATA[source]}


def validation_caption(wildcards):
    """The figure's caption for Snakemake's report (reStructuredText: |…| would be a
    substitution)."""
    return VALIDATION_FIGURES[wildcards.vfigure]["caption"].replace("|", "\\|")


rule validation_opensees:
    output:
        VALIDATION_DATA["opensees"],
    log:
        "results/logs/validation/opensees.log",
    threads: 1
    params:
        settings=STUDY.base_settings,
        opensees=VALIDATION.get("opensees") or {},
        source=SOURCE["solver"],
        validation=VALIDATION_SOURCE,
    script:
        "../scripts/validation_opensees.py"


rule validation_mesh:
    output:
        VALIDATION_DATA["mesh"],
    log:
        "results/logs/validation/mesh_convergence.log",
    threads: 1
    params:
        study="mesh",
        settings=STUDY.base_settings,
        sizes=VALIDATION.get("element_counts"),
        source=SOURCE["solver"],
        validation=VALIDATION_SOURCE,
    script:
        "../scripts/validation_convergence.py"


rule validation_time_step:
    output:
        VALIDATION_DATA["time_step"],
    log:
        "results/logs/validation/time_step_convergence.log",
    threads: 1
    params:
        study="time_step",
        settings=STUDY.base_settings,
        sizes=VALIDATION.get("time_steps"),
        source=SOURCE["solver"],
        validation=VALIDATION_SOURCE,
    script:
        "../scripts/validation_convergence.py"


rule validation_balances:
    input:
        [case_path(name) for name in STUDY.cases],
    output:
        VALIDATION_DATA["balances"],
    log:
        "results/logs/validation/balances.log",
    threads: 1
    params:
        cases=list(STUDY.cases),
        source=SOURCE["study"],
        validation=VALIDATION_SOURCE,
    script:
        "../scripts/validation_balances.py"


rule validation_figure:
    input:
        unpack(validation_figure_inputs),
    output:
        png=report(
            "results/validation/{vfigure}.png",
            caption="../report/validation_figure.rst",
            category="Validation",
            labels={"figure": "{vfigure}"},
        ),
        svg="results/validation/{vfigure}.svg",
    log:
        "results/logs/validation/figures/{vfigure}.log",
    wildcard_constraints:
        vfigure="|".join(VALIDATION_FIGURES),
    threads: 1
    params:
        caption=validation_caption,
        source=SOURCE["plotting"],
    script:
        "../scripts/validation_figure.py"
