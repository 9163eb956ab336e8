# The parametric study of elastokin (docs/model.md §13): `snakemake --cores 2` from here runs every
# case, sweep, figure and the report; config/config.yaml is the study, config/README.md explains
# it. The rules live in workflow/rules/, their scripts (thin adapters) in workflow/scripts/.
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")


configfile: str(Path(workflow.basedir) / "config" / "config.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/workspace.smk"
include: "workflow/rules/optimisation.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/variants.smk"
include: "workflow/rules/report.smk"


onstart:
    # load the solver's compiled kernels in this process first, compiling them if numba's
    # cache is cold (after an install or a change of the solver's code, about 18 s): jobs that
    # start together would otherwise each compile them (a first run of the default study took
    # 303 s against 229 s). Once they are cached for this solver and base case, the marker
    # spares later runs the load (1.3 s before the first job)
    marker = provenance.kernels_warm_marker(SOURCE["solver"], STUDY.base_settings)
    if marker is None or not marker.exists():
        from elastokin.solve.run import compile_kernels
        from elastokin.study.lowpass import load_kernel

        seconds, _ = compile_kernels(STUDY.base_settings)
        load_kernel()
        if marker is not None:
            provenance.mark_kernels_warm(marker)
        if seconds > 5:
            print(
                f"elastokin: solver kernels compiled in {seconds:.0f} s",
                file=sys.stderr,
            )


rule all:
    default_target: True
    input:
        all_targets(),
