# Default Snakemake profile, found by itself when snakemake runs from the repository root.
# `snakemake --cores 2` then also: reruns jobs left incomplete by a crash or kill, prints the log
# of a failed job, and goes on with the jobs that do not depend on it.
rerun-incomplete: true
show-failed-logs: true
keep-going: true
printshellcmds: true
# The ILP scheduler runs a solver process at every scheduling round, which on two cores takes
# CPU from the jobs (the default study: 58 s with it, 50 s without); with no temporary files
# it would optimise nothing the greedy one misses (it follows the rule priorities as well).
scheduler: greedy
