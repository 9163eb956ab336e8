# Default Snakemake profile, found by itself when snakemake runs from the repository root.
# `snakemake --cores 2` then also: reruns jobs left incomplete by a crash or kill, prints the log
# of a failed job, and goes on with the jobs that do not depend on it.
rerun-incomplete: true
show-failed-logs: true
keep-going: true
printshellcmds: true
