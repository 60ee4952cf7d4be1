# The paper's scale (Haeri 2017, Table 1 and Section 3.2), for a cluster:
#   snakemake --configfile config/paper.yaml --cores N   (or a cluster profile)
# An overlay on config/config.yaml: Snakemake merges this file over it (dicts
# key by key, a list replaces the list), so only what differs is here.
# Domain of Table 1: L_x = 2.46 mm = 24.6 D (periodic), L_y = 0.04 m = 400 D
# (the bed's length), L_z = 0.03 m = 300 D (the box is open at the top, so L_z
# only bounds the blade: its top at 100 D). The blade speed of the Fig. 6 sweep
# is not given in the text: V = 0.03 m/s (the lowest of Fig. 11) is this
# config's choice.
# The sweep is the paper's 48 runs: Fig. 6's 3 x 3 x 5 grid and Fig. 6f's
# three extra n_s at the best (a_s, b_s). The jamming study (Section 3.1,
# Fig. 5) is its 60 runs: 20^3 rods, 10 volume fractions across 0.58 and 6
# shear rates (gamma-dot* ~ 1.3e-4 .. 6.5e-3). Keys and units: config/README.md.
fidelity: paper             # Table 1's domain, S_F 5, 20^3 rods: config/fidelity.yaml's paper level
domain:
  floor: smooth             # the paper's wall (its bed slides along it: docs/results.md); rough for the default's base
bed:
  max_settle_time: 0.5      # s
  # one bed: a 400 D run measures ~70 times the default's bodies, and every
  # further seed adds the sweep's cost again (docs/performance.md); with one
  # bed the blade summary says it has no interval
  seeds: [4242]
blade:
  top: 100.0                # [D]
roller: {radius: 100.0, angular_velocity: 10.0}
sweep:                      # Fig. 6: a_s x b_s x n_s (45 runs), and n_s 7.5/10/15 at the best (a_s, b_s)
  - {n_s: 0.5, a_s: 10.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 10.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 10.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 10.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 10.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 10.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 10.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 10.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 10.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 10.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 10.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 10.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 10.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 10.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 10.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 25.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 25.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 25.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 25.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 25.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 25.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 25.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 25.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 25.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 25.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 25.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 25.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 25.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 25.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 25.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 100.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 100.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 100.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 100.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 100.0, b_s: 20.0, velocity: 0.03}
  - {n_s: 0.5, a_s: 100.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.0, a_s: 100.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 1.5, a_s: 100.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 2.0, a_s: 100.0, b_s: 50.0, velocity: 0.03}
  - {n_s: 5.0, a_s: 100.0, b_s: 50.0, velocity: 0.03}
  # Fig. 6f: at the paper's optimum (a_s, b_s) = (100, 10) D (Section 3.2; the text
  # does not name Fig. 6f's a_s, b_s); if this sweep finds another, add rows there
  - {n_s: 7.5, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 10.0, a_s: 100.0, b_s: 10.0, velocity: 0.03}
  - {n_s: 15.0, a_s: 100.0, b_s: 10.0, velocity: 0.03}
run: {ranks_bed: 8, ranks_spreading: 4, ranks_shear: 8, checkpoint_steps: 100000}

shear:
  volume_fractions: [0.50, 0.54, 0.56, 0.57, 0.575, 0.58, 0.585, 0.59, 0.60, 0.62]
  shear_rates: [100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0]
  strain: 10.0
  bond_stiffness: 10.0

# Fig. 11: the unscaled optimum blade (a_s = 100 D, b_s = 50 D) and the roller
# at three speeds from the paper's lowest, 0.03 m/s, three seeds each
grain_study:
  domain: {width: 24.6, bed_length: 400.0}
  bed: {thickness: 10.0}
  analysis: {box: {y: [50.0, 350.0], depth_below_surface: 1.5}}
  velocities: [0.03, 0.06, 0.09]
  seeds: [4242, 4243, 4244]
