# tiny scene for the end-to-end test (minutes on 2 cores)
fidelity: quick             # every knob is also set below, for this tiny scene
material:
  sphere_diameter: 0.0001
  density: 1300.0
  gravity: 9.81
contact:
  k_n: 1500.0
  restitution: 0.5
  kt_over_kn: 0.2857142857142857
  gammat_over_gamman: 0.5
  friction: 0.5
  rolling_friction: 0.005
  timestep_fraction: 0.05
rods:
  overlap: 0.5
  aspect_ratios:
  - 1.5
  - 2.0
  - 2.5
  fractions:
  - 0.5
  - 0.3
  - 0.2
domain:
  width: 5.0
  bed_length: 10.0
bed:
  thickness: 6.0
  packing_guess: 0.5
  pour_velocity: 0.1
  ke_per_body: 1.0e-13
  check_interval: 0.0002
  max_settle_time: 0.05
  seed: 4242
spreading:
  gap: 3.0
  start_clearance: 1.0
  travel_beyond_bed: 1.0
blade:
  top: 12.0
  sphere_diameter: 1.0
  sphere_spacing: 0.5
roller:
  radius: 5.0
  angular_velocity: 100.0
sweep:
  - {n_s: 2.0, a_s: 4.0, b_s: 4.0, velocity: 0.25}
  - {n_s: 5.0, a_s: 4.0, b_s: 4.0, velocity: 0.25}
analysis:
  box:
    y:
    - 2.0
    - 8.0
    depth_below_surface: 0.0
  height_samples: 1000
run:
  ranks_bed: 1
  ranks_spreading: 1
  ranks_shear: 1
  thermo_interval: 0.001
  checkpoint_steps: 1000000

shear:                      # 27 rods, one jammed and one flowing phi, two rates
  lattice: 3
  volume_fractions: [0.4, 0.62]
  shear_rates: [2000.0, 8000.0]
  strain: 1.0
  sample_strain: 0.01
  bond_stiffness: 3.0
  initial_velocity: 1.0
  seed: 3

grains:                     # realistic grains from SEM images (Section 4.1)
  sizes:                    # m, largest extent; image resources/sem/{name}.png (or .tif)
    grain1: 2.0e-4
    grain2: 1.75e-4
  cells: 20                 # stair-step cells per direction of each bounding box
  smoothing: 5.0            # S_F of the molecule files
  smoothing_report: [1.0, 3.0, 5.0]   # S_F values whose sphere counts are reported
  mc_seed: 7                # seed of the Monte Carlo check of Table 2

grain_study:
  domain: {width: 4.0, bed_length: 8.0}
  bed_thickness: 8.0
  gap: 4.0
  analysis_y: [1.0, 7.0]
  depth_below_surface: 0.0
  blade: {n_s: 5.0, a_s: 100.0, b_s: 50.0}
  velocities: [0.2, 0.4]
  seeds: [1, 2]

tradeoff:                   # the tradeoff target on the tiny scene: a bed knob, a blade knob, the box
  seeds: [1]                # one replicate: the plumbing is tested here, the statistics in test_tradeoff.py
  case: {n_s: 5.0, a_s: 4.0, b_s: 4.0, velocity: 0.25}
  reference:
    contact.timestep_fraction: 0.05
    analysis.box.y: [2.0, 8.0]
    blade.sphere_spacing: 0.5
  cheaper:
    contact.timestep_fraction: [0.1]
    analysis.box.y: [[3.0, 7.0]]
    blade.sphere_spacing: [0.75]
  smoothing: [3.0, 5.0]
