# SLURM profile: `snakemake --profile profiles/slurm` from the repository root submits every job
# (but the target rule `all`) to SLURM through the official executor plugin,
# snakemake-executor-plugin-slurm 2.x (pip install -e ".[slurm]"). Each job is one sbatch job
# that runs a one-job Snakemake inside it (through srun), so the working directory (-d) and the
# virtual environment must be on a file system that the compute nodes see.
#
# The study: config/config.yaml, or another study file for the same command (one key, which
# Snakemake hands to every job it submits; --configfile with --replace-workflow-config does not
# reach the jobs):
#   snakemake --profile profiles/slurm -d SCRATCH --config study=$PWD/config/tiny.yaml
#
# On a cluster with an accounting database (slurmdbd) nothing more is needed: the plugin asks
# `sacct` for the state of its jobs, and checks the account with `sacctmgr`. On a cluster without
# one (AccountingStorageType=accounting_storage/none, `sacct` then fails) ask `squeue` instead:
#   --slurm-status-command squeue      (or `slurm-status-command: squeue` below)
# squeue only knows a job until MinJobAge seconds after its end (slurm.conf, default 300 s), so
# MinJobAge must be well above the time between two status checks (the plugin needs at least
# 3 × --slurm-init-seconds-before-status-checks, default 40 s, and checks up to every 180 s;
# tests/test_slurm.py runs its cluster with MinJobAge=86400). There `sacctmgr` finds no account
# either (a warning only); give the account and the partition anyway, or --slurm-no-account.
#
# The rules that read results and draw the figures, tables and report (`group: aggregation` in
# workflow/rules) go to SLURM as one job, which runs them two at a time: without a limit the
# group's job would ask for the CPUs and memory of all its rules that could run side by side.
# `--groups RULE=NAME` gives a rule a group of its own; a higher cpus_per_task below lets more
# of them run at once (cpus_per_task is then a limit per submitted job, not for the workflow).
# The group's job asks for the sum of its rules' runtimes in series (the tiny study's: 1 h 40 min
# at the default 10 min a rule, for 2 min of work); where the queue favours short jobs, give its
# rules less, e.g. --set-resources report:runtime=3 claims:runtime=3.
#
# Each chunk of cases is one job. The study's `execution.chunk_size: auto` cuts chunks for two
# cores (up to 64 cases each: 100 cases make 2 jobs); to use more of a cluster, give the study
# about as many chunks as the cores you can get (config/README.md, execution.chunk_size).
#
# The per-rule resources (runtime in minutes, mem_mb) come from the rules; these are the
# defaults of the others. A --default-resources on the command line replaces this whole list,
# so repeat runtime, mem_mb and cpus_per_task there:
#   --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION runtime=10 mem_mb=1000
#   cpus_per_task=1
executor: slurm
jobs: 100
latency-wait: 60           # s, for a shared (network) file system that shows new files late
rerun-incomplete: true
show-failed-logs: true
keep-going: true
# slurm-status-command: squeue   # without an accounting database (see above)
set-resource-scopes:
  cpus_per_task: local
resources:
  cpus_per_task: 2         # CPUs of a group's job
default-resources:
  slurm_account: ""        # your project account (sbatch --account); empty: guessed with sacct
  slurm_partition: ""      # e.g. short (sbatch --partition); empty: the cluster's default one
  runtime: 10              # minutes
  mem_mb: 1000
  cpus_per_task: 1
