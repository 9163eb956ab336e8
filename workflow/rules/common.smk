# The study, built once from the validated configuration, the paths of its results and the
# input functions of every rule. All the logic (case names, sweeps, indicators, claims) is in
# the package elastokin (elastokin.study); this file only asks it.
import compileall
import sys
from pathlib import Path

import elastokin
from elastokin import provenance
from elastokin.errors import ElastokinError
from elastokin.model.settings import read_settings
from elastokin.present.captions import rst_text
from elastokin.present.validation_figures import VALIDATION_FIGURES
from elastokin.study import spec as ek
from elastokin.study.sensitivity import spec_as_dict
from elastokin.present.sensitivity_figures import SENSITIVITY_CAPTION
from elastokin.present.workspace_figures import WORKSPACE_CAPTION
from elastokin.present.optimisation_figures import OPTIMISATION_CAPTION
from elastokin.study.optimisation import spec_as_dict as optimisation_spec_as_dict


def study_config_dir():
    """The directory relative paths of the study resolve from: that of the last configuration
    file that sets base_case, the command line's (--configfile) before config/config.yaml.
    """
    given = [Path(p).resolve() for p in workflow.overwrite_configfiles or ()]
    own = [Path(p).resolve() for p in workflow.configfiles]
    for path in [*reversed(given), *reversed([p for p in own if p not in given])]:
        if "base_case" in (read_settings(path) or {}):
            return path.parent
    return Path(workflow.basedir) / "config"


def study_configuration():
    """The study's configuration and the directory its paths resolve from.

    `--config study=FILE` chooses a study file that replaces config/config.yaml as a whole
    (FILE relative to the working directory, -d). It is one plain key, which Snakemake hands to
    every job it starts (on a cluster too), so a job sees the same study as the workflow that
    submitted it; without it, the study is config/config.yaml (merged with any --configfile).
    """
    if config.get("study"):
        path = Path(config["study"]).resolve()
        return read_settings(path), path.parent
    return {k: v for k, v in config.items() if k != "study"}, study_config_dir()


# Byte-compile the package once, here: every job is a new Python process, and where Python
# does not write its bytecode cache itself (PYTHONDONTWRITEBYTECODE, common in containers) each
# would compile the package's source again (~0.25 s a job). A read-only install stays as it is.
compileall.compile_dir(Path(elastokin.__file__).parent, quiet=2)

# The study, validated against the package's schema (elastokin/study/data/study.schema.yaml)
# with every case built and its motion checked against the workspace: a bad value stops the
# workflow here, with one line, before any job runs.
# The sensitivity study's sample is kept in SAMPLE_CACHE: drawing it imports SALib's sampler
# (and scipy.stats), about 1 s at every start of the workflow and of every cluster job.
SAMPLE_CACHE = "results/.cache/sensitivity"
try:
    STUDY = ek.build_study(*study_configuration(), sample_cache=SAMPLE_CACHE)
except ElastokinError as exc:
    sys.exit(f"elastokin: error: {exc}")
# the source digest of each stage: a change to the code of a stage reruns what it made
SOURCE = provenance.source_digests()


wildcard_constraints:
    case="[^/]+",
    sweep="[^/]+",
    figure="[^/]+",


def case_path(name):
    return f"results/cases/{name}.nc"


# the chunk that computes each case, and the summary of each chunk: the indicators of its
# cases in one file (elastokin.io.summaries), which the steps that need every case of a large
# study read instead of a file a case
CHUNK_OF = {case: chunk for chunk, cases in STUDY.chunks.items() for case in cases}


def summary_path(chunk):
    return f"results/chunks/{chunk}.nc"


def summary_paths(cases):
    """The summaries of the chunks that compute ``cases``, each once, in the chunks' order."""
    return list(dict.fromkeys(summary_path(CHUNK_OF[case]) for case in cases))


def figure_paths(names, ext):
    return [f"results/figures/{name}.{ext}" for name in names]


def figure_captions(names):
    """The captions of the job's figures, by name (Snakemake's report shows them all with each
    figure of the job)."""
    return {name: rst_text(STUDY.figure(name).caption) for name in names}


def validation_figure_inputs(names):
    """The datasets the validation figures ``names`` are drawn from, by source; the energy
    balance figure also reads the balances' tolerance."""
    inputs = {}
    for name in names:
        source = VALIDATION_FIGURES[name]["source"]
        if source == "base_case":
            inputs |= {
                "base_case": case_path(ek.BASE),
                "balances": VALIDATION_DATA["balances"],
            }
        else:
            inputs[source] = VALIDATION_DATA[source]
    return inputs


SENSITIVITY_TARGETS = (
    [
        "results/sensitivity/sobol.nc",
        "results/tables/sobol_ranking.csv",
        "results/figures/sensitivity.png",
        "results/figures/sensitivity.svg",
    ]
    if STUDY.sensitivity is not None
    else []
)


WORKSPACE_TARGETS = (
    [
        "results/workspace/map.nc",
        "results/figures/workspace_map.png",
        "results/figures/workspace_map.svg",
    ]
    if STUDY.workspace is not None
    else []
)


OPTIMISATION_TARGETS = (
    [
        "results/optimisation/designs.nc",
        "results/optimisation/optimum.nc",
        "results/figures/optimisation.png",
        "results/figures/optimisation.svg",
    ]
    if STUDY.optimisation is not None
    else []
)


def all_targets():
    """Everything `snakemake` builds by default: every case, sweep, table, figure, the
    chapters of the report that need no case and that the study asks for (`report.chapters`:
    VALIDATION_TARGETS, validation.smk; MODES_TARGETS, modes.smk; the model-variant table),
    the report."""
    return [
        *(case_path(name) for name in STUDY.cases),
        *expand("results/sweeps/{sweep}.nc", sweep=STUDY.sweeps),
        "results/tables/indicators.csv",
        "results/tables/claims.csv",
        *chapter("model_variants", MODEL_VARIANTS),
        *expand(
            "results/figures/{figure}.{ext}", figure=STUDY.figures, ext=("png", "svg")
        ),
        *chapter("validation", *VALIDATION_TARGETS),
        *SENSITIVITY_TARGETS,
        *WORKSPACE_TARGETS,
        *OPTIMISATION_TARGETS,
        *chapter("modes", *MODES_TARGETS),
        "results/report/report.html",
        "results/report/report.pdf",
    ]


# The report's chapters that need no case (report.chapters; elastokin.study.spec.FIXED_CHAPTERS).
# A chapter left out is neither a default target nor an input of the report; its rules stay,
# so that its targets can still be asked for by name.
CHAPTERS = frozenset(STUDY.report["chapters"])
MODEL_VARIANTS = "results/tables/model_variants.csv"


def chapter(name, *paths):
    """``paths`` as a list where the study's report has the chapter ``name``, else []."""
    return list(paths) if name in CHAPTERS else []


# Job priorities. A study's longest chain is a chunk of cases -> its sweeps -> the indicator
# table -> the claims -> the report: its jobs go first whenever they are ready. The fixed
# chapters that need no case fill the cores around them, the longest of their chains first
# (the OpenSees cross-check and the convergence studies, then their figures, then the modes
# and their figure and the model variants), and the figures of the sweeps (priority 0) come
# last. With the validation first, the cases of a 101-case study started 13 s late and the
# study took 83 s instead of 70 s; with the modes and the model variants among the figures,
# the mode-shape figure and the report ran alone on one core at the end; with them beside the
# validation, the OpenSees cross-check started last and its figure job ran alone instead.
# The jobs that take both cores and need no case (the design optimisation and the workspace
# map) go before everything: later, each waited for both cores to be free, so the single-core
# jobs ahead of it ran with the other core idle (the default study: 13 s of it in 150 s).
WHOLE_MACHINE_PRIORITY = 40
CASES_PRIORITY = 30
SWEEPS_PRIORITY = 20
VALIDATION_PRIORITY = 10
FIXED_CHAPTERS_PRIORITY = 5

# On a cluster, the rules that read results (the sweeps, tables, Sobol indices, energy balances,
# figures, the two small model studies and the report) go to the batch system as one job of this
# group: the study's short jobs would each wait for the queue and start a Snakemake of their
# own. Run locally, groups change nothing. profiles/slurm says how many CPUs the group's job
# asks for.
AGGREGATION = "aggregation"
