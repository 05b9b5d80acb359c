# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, from
# environment-cluster.lock: bash scripts/setup_env.sh --cluster).  Use:
#
#   .venv-cluster/bin/snakemake --workflow-profile workflow/profiles/slurm
#
# On a real cluster set the account and the partition (default-resources below, or
# --default-resources slurm_account=... slurm_partition=...).  The single-node test
# (tests/workflow/test_slurm.py) adds --slurm-no-account and --slurm-status-command squeue:
# it has no accounting database (slurmdbd), so sacct has no records.
executor: slurm
jobs: 100                      # jobs queued at once
latency-wait: 60               # shared file systems show outputs late
retries: 1                     # a node failure reruns the job once
seconds-between-status-checks: 10
max-status-checks-per-second: 2
rerun-incomplete: true
printshellcmds: true
default-resources:
  runtime: 10                  # minutes
  mem_mb: 1000
  # slurm_account: your_account
  # slurm_partition: your_partition
# Sub-second work is not worth a cluster job: config_used and report_table are local
# rules of the workflow; the main seed's identification and its fit run as one job (the
# fidelity seeds' are one rule, fidelity_models), the small
# table steps two to a job, and so do the few-second runs (sweep points, sensitivity runs,
# population chunks): each cluster job also pays a Snakemake start inside it.
groups:
  identify: identification
  fit_model: identification
  seek_table: tables
  settling_summary: tables
  fitted_model_table: tables
  sensitivity: tables
  fidelity: tables
  sweep_point: sweeps
  sensitivity_runs: sensitivity
  population_chunk: population
group-components:
  tables: 2
  sweeps: 2
  sensitivity: 2
  population: 2
# runtime (minutes) 3x and mem_mb 2x the worst of the rules' benchmark: files
# (scripts/profile_resources.py on the default study, 2-core machine; minimum 5 min, 1000 MB)
set-resources:
  block_diagram:
    runtime: 5
    mem_mb: 1000
  config_used:
    runtime: 5
    mem_mb: 1000
  fidelity:
    runtime: 5
    mem_mb: 1000
  fidelity_models:
    runtime: 5
    mem_mb: 1000
  fidelity_runs_nonadaptive:
    runtime: 5
    mem_mb: 1000
  figure_frf:
    runtime: 5
    mem_mb: 1000
  figure_identified_vs_true:
    runtime: 5
    mem_mb: 1000
  figure_magnitude_vs_track:
    runtime: 5
    mem_mb: 1000
  fit_model:
    runtime: 5
    mem_mb: 1000
  fitted_model_table:
    runtime: 5
    mem_mb: 1000
  identify:
    runtime: 5
    mem_mb: 1000
  inverse_comparison:
    runtime: 5
    mem_mb: 1000
  longrun_run:
    runtime: 5
    mem_mb: 1000
  longrun_table:
    runtime: 5
    mem_mb: 1000
  mechanism:
    runtime: 5
    mem_mb: 1000
  nmp_tracking:
    runtime: 5
    mem_mb: 1000
  paper:
    runtime: 5
    mem_mb: 1000
  population_chunk:
    runtime: 5
    mem_mb: 1000
  population_table:
    runtime: 5
    mem_mb: 1000
  report_table:
    runtime: 5
    mem_mb: 1000
  seek_figure:
    runtime: 5
    mem_mb: 1000
  seek_run_nonadaptive:
    runtime: 5
    mem_mb: 1000
  seek_runs:
    runtime: 5
    mem_mb: 1000
  seek_table:
    runtime: 5
    mem_mb: 1000
  sensitivity:
    runtime: 5
    mem_mb: 1000
  sensitivity_fits:
    runtime: 5
    mem_mb: 1000
  sensitivity_runs:
    runtime: 5
    mem_mb: 1000
  settling_summary:
    runtime: 5
    mem_mb: 1000
  sweep_point:
    runtime: 5
    mem_mb: 1000
  sweep_table:
    runtime: 5
    mem_mb: 1000
