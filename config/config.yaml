# powderbed default scene: sized for a 2-core workstation (see config/README.md
# for every key and its unit). config/paper.yaml (the paper's scale) and
# .test/config/config.yaml (the test scene) are overlays on this file.

# The knobs that cost run time are set together by one key: `fidelity` picks a
# level of config/fidelity.yaml (quick, standard, paper). A knob written in its
# own section below wins over the level (e.g. `contact: {timestep_fraction:
# 0.02}`); each knob's range is what the stability tests cover (config/README.md).
fidelity: standard

material:
  sphere_diameter: 1.0e-4   # m, D_sph: lengths marked [D] below are in units of it
  density: 1300.0           # kg/m3, PEEK
  gravity: 9.81             # m/s2

contact:
  k_n: 1500.0               # N/m
  restitution: 0.5
  kt_over_kn: 0.2857142857142857   # 2/7
  gammat_over_gamman: 0.5
  friction: 0.5             # mu_c
  rolling_friction: 0.005   # mu_r, bottom wall only

rods:
  overlap: 0.5              # [D]
  aspect_ratios: [1.5, 2.0, 2.5]
  fractions: [0.5, 0.3, 0.2]   # number fractions, same order

bed:
  thickness: 10.0           # [D], delta_init: sets the number of bodies poured
  packing_guess: 0.5        # solid fraction assumed to turn the thickness into a body count
  pour_velocity: 0.1        # m/s, downward speed of the bodies as they start to fall
  check_interval: 2.0e-4    # s, how often the settling criterion is checked
  max_settle_time: 0.1      # s, the rule fails if the bed has not settled by then
  seeds: [4242, 4243, 4244]  # one poured bed per seed: every sweep blade runs on each

domain:                     # width and bed_length come from the fidelity level
  floor: rough              # rough: fixed spheres of D on the wall (gap and dam count from their top); smooth: the paper's wall, on which the heap slides the bed (docs/results.md)

spreading:                  # both spreaders
  gap: 5.0                  # [D], delta: lowest point above the floor
  start_clearance: 1.0      # [D], front edge behind the rearmost sphere above the gap
  travel_beyond_bed: 2.0    # [D], last point touching the layer ends this far past the bed
  settle_time: 0.01         # s, then the spreader stands still while the layer comes to rest
  dam_height: 0.0           # [D], a wall across the bed's far end up to this height above the floor (0: none)

blade:
  top: 21.0                 # [D], top edge above the wall: the heap must not spill over it
  straight_edge_thickness: 2.0  # [D], the baseline plate (n_s = inf), run at every sweep V

roller:                     # counter-rotating roller (grain study)
  radius: 6.0               # [D], at least the gap
  angular_velocity: 125.0   # rad/s, >= 0: front face up, lowest point moving forward (omega R = 0.075 m/s)

# the rod sweep, one row per blade run: Eq. 6's n_s, a_s [D], b_s [D]; V m/s.
# Only what fits the main job's 60 min beside the grain study (README, "Run
# it"); the paper's whole grid on this scene is config/grid.yaml
sweep:
  - {n_s: 5.0, a_s: 10.0, b_s: 10.0, velocity: 0.1}

analysis:
  height_samples: 5000      # surface heights for epsilon (Eq. 11)
  objective: phi_layer_gap  # the measure spreaders are ranked by: the deposited packing (docs/model.md, "Which measure ranks spreaders")

run:
  ranks_bed: 1              # MPI ranks for the rainfall: a default bed (2-3 k spheres) is no faster on 2 (docs/performance.md), and the beds pour side by side
  ranks_spreading: 1        # MPI ranks per spreading run (runs go in parallel)
  ranks_shear: 1            # MPI ranks per shear-flow run
  thermo_interval: 1.0e-3   # s of simulated time between thermo lines
  snapshots: 0               # frames each spreading run dumps along the way, drawn as a strip (0: none)
  throughputs: null          # a finished run's results/tables/throughputs.json: DEM jobs' walltimes from the cost model
  checkpoint_steps: 1000000 # a bed, spreading or shear run restarts from a checkpoint this many steps apart (0: none)

active_window:              # bodies at rest leave a spreading run's integration (docs/performance.md)
  enabled: false            # until bench_active_window.py validates it
  rest_speed: 1.0e-3        # m/s, a body's fastest sphere below it, and its move since the last regroup below it times the interval
  rest_time: 1.0e-3         # s at rest before a body freezes (two regroups)
  margin: 3.0               # [D], nothing frozen within it of a moving body's sphere
  ahead: 1000.0             # [D], nor within it ahead of the spreader's front: on the smooth floor the push creeps through the whole bed
  interval: 5.0e-4          # s between regroups (a LAMMPS process each)
  hit_weights: 5.0          # a frozen body's contact with a moving one above this many of its weights is a hit
  early_end: false          # end once the box's bodies are frozen and the spreader has passed it
  early_end_margin: 6.0     # [D], its rear this far past the box's far end

shear:                      # Section 3.1, Fig. 5: simple shear of the rod mix, Lees-Edwards boundaries
  volume_fractions: [0.50, 0.55, 0.58, 0.61]   # phi, each compressed to from the lattice
  shear_rates: [1000.0, 3000.0, 10000.0]       # 1/s, gamma-dot (gamma-dot* = 1.3e-3 .. 1.3e-2)
  strain: 4.0               # shear strain of each run, after the compression
  sample_strain: 0.01       # shear strain between two stress samples
  bond_stiffness: 3.0       # [k_n], the bonds holding a rod's spheres together (>= 1)
  initial_velocity: 1.0     # [gamma-dot D_eqv], random velocity of each rod on the lattice
  seed: 11

grains:                     # realistic grains from SEM images (Section 4.1)
  sizes:                    # m, largest extent (as long as the rods); image resources/sem/{name}.png (or .tif)
    grain1: 2.0e-4
    grain2: 1.75e-4
    grain3: 2.25e-4
    grain4: 2.0e-4
    grain5: 1.875e-4
    grain6: 2.125e-4
  cells: 50                 # stair-step cells per direction of each bounding box
  profile: flat_top         # depth of an SEM image's grain: flat_top (a milled fragment) or dome (rounded)
  radii: fitted             # fitted: the union keeps the grain's shape; covering: the paper's R_ca + S_F w/2
  depth_maps: {}            # {name: {pixel_size: m, height_scale: m per unit}} of measured maps in resources/depth/
  smoothing_report: [1.0, 3.0, 5.0]   # S_F values whose sphere counts are reported

grain_study:                # Section 4.2, Fig. 11: roller vs optimised blade, grains 1-6 in equal numbers
  domain:
    width: 4.0              # [D], periodic
    bed_length: 8.0         # [D]
    floor: smooth
  bed:
    thickness: 8.0          # [D]
  spreading:
    gap: 5.0                # [D], both spreaders
    settle_time: 0.015      # s, the spreaders stand still after the pass (the grains' layer settles slower)
  analysis:
    box:
      y: [1.5, 7.5]         # [D], measurement box along the bed
      depth_below_surface: 0.5  # [D], box top below the mean surface (the grains lie flat: 0.5-0.9 D thick)
  blade:                    # the paper's optimum; a_s, b_s scaled by bed_length / 400 D (here 2, 1)
    n_s: 5.0
    a_s: 100.0              # [D]
    b_s: 50.0               # [D]
  velocities: [0.1]         # m/s, V of both spreaders (0.1-0.2: config/grid.yaml; the paper's 0.03-0.09: config/paper.yaml)
  seeds: [4242, 4243, 4244] # one poured bed per seed: the replicates

tradeoff:                   # `snakemake tradeoff`: what each fidelity knob costs in accuracy (not in `all`)
  seeds: [101, 102, 103]    # replicate beds of every setting: their spread is the noise
  case: {n_s: 2.0, a_s: 10.0, b_s: 10.0, velocity: 0.25}   # the reference blade run (a_s, b_s [D], V m/s)
  reference:                # the most accurate value of each knob a 2-core machine affords here
    contact.timestep_fraction: 0.05
    domain.width: 5.0
    domain.bed_length: 12.0
    analysis.box.y: [3.0, 9.0]
    analysis.box.depth_below_surface: 0.5   # the layer this short bed leaves is ~2 D thick
    blade.sphere_diameter: 1.0
    blade.sphere_spacing: 0.5
    bed.ke_per_body: 1.0e-14
  cheaper:                  # each knob alone at these values, every other at the reference
    contact.timestep_fraction: [0.1]
    domain.width: [4.0]
    domain.bed_length: [8.0]
    analysis.box.y: [[4.0, 8.0]]
    blade.sphere_spacing: [0.75, 0.9]
    bed.ke_per_body: [1.0e-13]
  smoothing: [1.0, 3.0, 5.0, 8.0]   # S_F of the MSA knob, on the first grain (no DEM)

scene_study:                # `snakemake scene_study_rods`, the scene study: blades on beds of each length and scene (not in `all`)
  lengths: [24.0, 48.0, 96.0]   # [D], 6 D wide; analysis.box.y scales with the length
  scenes:                   # named sets of overrides of the rod scene
    smooth: {domain.floor: smooth}
    rough: {domain.floor: rough}
    dam: {domain.floor: smooth, spreading.dam_height: 3.0}   # the paper's wall, the bed's far end walled up to 3 D (the gap is 5 D)
  reference_scene: smooth   # every scene is compared with the longest bed in it
  velocities: [0.1]         # m/s
  blades:                   # besides the straight edge
    - {n_s: 5.0, a_s: 10.0, b_s: 10.0}
    # the paper's optimum: 200 D thick. Every pass ends with the blade's rear 2 D past the
    # bed's end, so its flat crosses the whole box at any length; its travel is the bed's
    # plus 200 D, 2.5x that of the blade above at 96 D and 4.8x at 24 D
    - {n_s: 5.0, a_s: 100.0, b_s: 10.0}
  seeds: [101, 102, 103]    # replicate beds of every length and scene
  snapshots: 48             # frames along each run (as run.snapshots): the heap at the box, the bed's motion ahead of the blade
  grains:                   # `snakemake scene_study_grains`: the grain study's scene by the same rule (not in `all`; a cluster's: docs/results.md)
    lengths: [8.0, 24.0, 48.0]   # [D], at grain_study.domain.width; grain_study.analysis.box.y scales with the length
    scenes: [smooth, rough]      # of scene_study.scenes
    seeds: [101, 102, 103]
    blade_top: 61.0         # [D], the paper's blade (grain_study.blade, b_s = 50 D) unscaled: its head reaches 56 D on the rough base

paper_claims:               # `snakemake paper_claims`: the paper's Fig. 6 claims on the default scene, on analysis.objective (not in `all`; powderbed.claims)
  claims: ["1", "2", "3", "5a", "5b", "5c"]   # ten spreaders on three beds and nine on two more: about 8 + 5 core-h by the record's runs; "4a" (b_s 50 D) and "4b" (n_s 7.5-15) add 12 runs of a_s 100 D (about 10 core-h)
  scene: rough              # of scene_study.scenes: the scene study's runs of the default's bed length serve both
  seeds: [101, 102, 103]    # the scene study's beds
  more_seeds: {"1": [104, 105], "2": [104, 105], "3": [104, 105]}  # two more beds for each claim three left unresolved
  velocity: 0.1             # m/s
  same_bound: 0.01          # "the same" / "agrees" only where each 95 % interval lies within +/- this
