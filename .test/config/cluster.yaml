# over .test/config/config.yaml for tests/test_cluster.py (a one-node Slurm of
# 2 cores): two ranks in every DEM job, so that each runs its ranks under the
# profile's srun inside its allocation, and a checkpoint every 20,000 steps, so
# that a one-minute walltime falls inside a run of several segments
run:
  ranks_bed: 2
  ranks_spreading: 2
  ranks_shear: 2
  checkpoint_steps: 20000
