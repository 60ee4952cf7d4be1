# over .test/config/cluster.yaml, for tests/test_cluster.py's walltime test
# alone: the grain study's roller at 0.05 m/s, a run of about 100 s of LAMMPS
# on two ranks, in segments of about 45 s (150,000 steps), so that the
# one-minute walltime the test gives it falls inside a segment: Slurm then ends
# the job (TIMEOUT) rather than refusing its next segment's srun
grain_study:
  velocities: [0.05]
  seeds: [1]
run:
  checkpoint_steps: 150000
