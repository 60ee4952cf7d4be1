# The paper's sweeps on the default scene: Fig. 6's grid on the rough base,
# 6 D x 24 D, and Fig. 11's grain study at three V, for when the main job's
# (config/config.yaml: the straight edge and n_s = 5, the grains at one V, so
# that it fits its 60 minutes) is not enough:
#   snakemake --cores N --configfile config/grid.yaml   (or a cluster profile)
# An overlay on config/config.yaml, like config/paper.yaml: only the sweeps
# and the blade's top differ. Its predicted cost is in the main job's
# results/tables/cost_model.csv (config "grid"): the a_s = 100 D blades are
# 200 D thick and travel 4.8 times as far as the a_s = 10 D ones on this bed.
# The rows: config/paper.yaml's, Fig. 6's a_s x b_s x n_s (45 runs) and Fig.
# 6f's n_s 7.5/10/15 at the paper's optimum (a_s, b_s) = (100, 10) D, at the
# default's V = 0.1 m/s instead of 0.03 m/s.
blade:
  # above the b_s = 50 D heads (the gap, 5 D, and the base, 1 D, below them);
  # every blade run of this config, the default's own rows too, is therefore
  # a run of its own, and the config writes in a results root of its own,
  # results/grid (powderbed.prepare.results_root): its beds, grain study at
  # V = 0.1 m/s and jamming study repeat the main job's there
  top: 60.0                 # [D]
grain_study:
  velocities: [0.1, 0.15, 0.2]  # m/s, the default's 0.1 and two faster
sweep:
  - {n_s: 0.5, a_s: 10.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 10.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 10.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 10.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 10.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 10.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 10.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 10.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 10.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 10.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 10.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 10.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 10.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 10.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 10.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 25.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 25.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 25.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 25.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 25.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 25.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 25.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 25.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 25.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 25.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 25.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 25.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 25.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 25.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 25.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 100.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 100.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 100.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 100.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 100.0, b_s: 20.0, velocity: 0.1}
  - {n_s: 0.5, a_s: 100.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.0, a_s: 100.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 1.5, a_s: 100.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 2.0, a_s: 100.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 5.0, a_s: 100.0, b_s: 50.0, velocity: 0.1}
  - {n_s: 7.5, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 10.0, a_s: 100.0, b_s: 10.0, velocity: 0.1}
  - {n_s: 15.0, a_s: 100.0, b_s: 10.0, velocity: 0.1}
