# SLURM profile (snakemake-executor-plugin-slurm: `pip install -e ".[cluster]"`)
# for the paper's scale:
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/paper.yaml
# Set your account and partition below (or with --default-resources). Runtimes
# are minutes, memory MB; DEM rules get `tasks` MPI ranks of one CPU each and
# run LAMMPS under srun. The ranks come from the cost model (README,
# results/tables/cost_model.csv); each DEM job's runtime too, when the config's
# `run.throughputs` names a finished run's results/tables/throughputs.json
# (twice its predicted core-hours over its ranks), else 12 h for a bed, 48 h for
# a spreading run, 72 h for a shear run (workflow/rules: predicted_runtime).
executor: slurm
jobs: 200
latency-wait: 60
# a job SLURM kills (node failure, walltime) is resubmitted and resumes from
# its last checkpoint (run.checkpoint_steps)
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
set-resources:
  rainfall_bed:
    tasks: 16
    cpus_per_task: 1
    mpi: srun
    mem_mb: 16000
  spread_blade:
    tasks: 8
    cpus_per_task: 1
    mpi: srun
    mem_mb: 8000
  spread_roller:
    tasks: 8
    cpus_per_task: 1
    mpi: srun
    mem_mb: 8000
  shear_flow:
    tasks: 16
    cpus_per_task: 1
    mpi: srun
    mem_mb: 16000
  analyse_run:
    runtime: 60
    mem_mb: 8000
  grain_discretisation:
    runtime: 30
    mem_mb: 4000
