# The study, built once from the validated configuration, and the paths of its results. All the
# logic (case names, sweeps, indicators, claims) is in elastokin.study; this file only asks it.
import compileall
from pathlib import Path

from elastokin import study as ek
from elastokin.config import read_settings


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


# Byte-compile the package once, here: every job is a new Python process, and where Python
# does not write its bytecode cache itself (PYTHONDONTWRITEBYTECODE, common in containers) each
# would compile the package's source again (~0.25 s a job). A read-only install stays as it is.
compileall.compile_dir(Path(ek.__file__).parent, quiet=2)

STUDY = ek.build_study(config, study_config_dir())
SOURCE = {part: ek.source_digest(part) for part in ek.SOURCE_PARTS}


wildcard_constraints:
    case="[^/]+",
    sweep="[^/]+",
    figure="[^/]+",


def case_path(name):
    return f"results/cases/{name}.nc"


def sweep_cases(wildcards):
    """The case datasets of a sweep, in the order of its grid."""
    return [case_path(name) for name in STUDY.sweep(wildcards.sweep).cases]


def rst_text(text):
    """Plain text for a reStructuredText caption of Snakemake's report (|…| would be a
    substitution)."""
    return text.replace("|", "\\|")


def all_targets():
    """Everything `snakemake` builds by default: every case, sweep, table, figure, the
    validation datasets and figures (VALIDATION_TARGETS, validation.smk), the report."""
    return [
        *(case_path(name) for name in STUDY.cases),
        *expand("results/sweeps/{sweep}.nc", sweep=STUDY.sweeps),
        "results/tables/indicators.csv",
        "results/tables/claims.csv",
        *expand(
            "results/figures/{figure}.{ext}", figure=STUDY.figures, ext=("png", "svg")
        ),
        *VALIDATION_TARGETS,
        "results/report/report.html",
        "results/report/report.pdf",
    ]
