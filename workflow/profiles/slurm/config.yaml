# Slurm profile (snakemake-executor-plugin-slurm: `pip install -e ".[cluster]"`)
# for the paper's scale:
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/paper.yaml
# Tested end to end on a one-node Slurm 22.05 with accounting (`make test-cluster`:
# tests/test_cluster.py fills in the account and partition and cuts tasks and
# memory to its node, and changes nothing else).
#
# What you set, for your cluster:
# - slurm_account, slurm_partition (default-resources): the workflow refuses to
#   submit while either is empty, naming it.
# - tasks (set-resources) and set-threads: each DEM job's MPI ranks, one CPU each;
#   keep the two equal. The walltime of a DEM job is its predicted core-hours over
#   its threads (below).
# - mem_mb: a job's memory in MB, for the whole job (all its ranks). A DEM job
#   needs about 0.85 GB for Snakemake and its Python driver, and per rank about
#   50 MB plus 1.3 kB per atom of the rank (peak RSS measured: docs/performance.md,
#   "Memory of a job"). The values below are at least twice that for the paper config's
#   largest jobs (beds and spreading runs of about a million atoms, shear runs
#   of 21,600) on the ranks below; scale them with the ranks and the atoms.
# - mpi: how a DEM job launches LAMMPS inside its allocation. The lammps wheel's
#   MPICH talks to Slurm over PMI-2, so srun is told so: a cluster whose default
#   (MpiDefault) is none or pmix would otherwise start each rank as a lone
#   1-rank run.
# Runtimes are minutes. Each DEM job's runtime is the cost model's prediction
# when the config's `run.throughputs` names a finished run's
# results/tables/throughputs.json (twice its predicted core-hours over its
# threads, at least 10 min), else 12 h for a bed, 48 h for a spreading run, 72 h
# for a shear run (workflow/rules/common.smk: predicted_runtime).
executor: slurm
jobs: 200
latency-wait: 60
# a job Slurm ends (walltime: TIMEOUT, node failure) is resubmitted and resumes
# from its last checkpoint (run.checkpoint_steps); tested with a 1-minute walltime
retries: 3
rerun-incomplete: true
default-resources:
  slurm_account: ""
  slurm_partition: ""
  runtime: 30
  mem_mb: 2000
set-threads:
  rainfall_bed: 16
  spread_blade: 8
  spread_roller: 8
  shear_flow: 16
  # the scene studies (config/scene_study.yaml): beds of 2,500-16,000 spheres,
  # cut along the bed's length (two ranks sped a 51,000-sphere run 1.9x; four
  # not measured, nor any on the grains' 4 D wide beds)
  scene_study_bed: 4
  scene_study_spread: 4
  scene_study_roll: 4
set-resources:
  rainfall_bed:
    tasks: 16
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 8000
  spread_blade:
    tasks: 8
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 8000
  spread_roller:
    tasks: 8
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 8000
  shear_flow:
    tasks: 16
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 4000
  scene_study_bed:
    tasks: 4
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 4000
  scene_study_spread:
    tasks: 4
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 4000
  scene_study_roll:
    tasks: 4
    cpus_per_task: 1
    mpi: srun --mpi=pmi2
    mem_mb: 4000
  # not measured at the paper's scale: the Voronoi analysis of a bed of a
  # million spheres
  analyse_run:
    runtime: 60
    mem_mb: 8000
  grain_discretisation:
    runtime: 30
    mem_mb: 4000
