# SLURM profile: `snakemake --profile profiles/slurm` from the repository root submits every job
# through the official executor plugin (pip install "elastokin[slurm]", i.e.
# snakemake-executor-plugin-slurm). Adapt the account and partition to your cluster; the per-rule
# resources (runtime in minutes, mem_mb) come from the rules, these are the defaults.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
show-failed-logs: true
keep-going: true
default-resources:
  slurm_account: ""        # e.g. your project account (sbatch --account)
  slurm_partition: ""      # e.g. short (sbatch --partition)
  runtime: 10              # minutes
  mem_mb: 1000
  cpus_per_task: 1
