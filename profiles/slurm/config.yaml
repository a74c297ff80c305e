# SLURM profile: `snakemake --profile profiles/slurm` submits every job through
# snakemake-executor-plugin-slurm (sbatch, and sacct for job states).
#
# Point it at your cluster by changing slurm_account and slurm_partition below (or give them on the
# command line: --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION, which replaces
# this whole list). `make test-slurm` runs it against a single-node SLURM on this machine, with the
# account and partition of that cluster.
executor: slurm
jobs: 50
# Submitted jobs run Snakemake itself on the node, from this checkout: the cluster needs this
# repository on a shared file system, and the project's .venv (make install) on the same path.
latency-wait: 30
rerun-incomplete: true
show-failed-logs: true
default-resources:
  slurm_account: hydromount
  slurm_partition: local
  # Every rule but a sweep chunk takes under a minute and 0.5 GB (benchmarks/*.tsv of `make all`).
  runtime: 10
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  # A sweep chunk: 1.0-1.6 s per point of the example sweep (benchmarks/sweeps/), 0.3 GB; 10 points
  # a chunk take ~16 s, so 15 min leaves room for 50x bigger chunks or slower points.
  sweep_chunk:
    runtime: 15
    mem_mb: 1000
  # The Fig. 8 sweep (250 points a model) takes 2-4 s with the fast solver, 4-6 min with the reference.
  fig8_sweep:
    runtime: 30
    mem_mb: 1500
