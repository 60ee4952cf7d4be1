# tiny scene for the end-to-end test (minutes on 2 cores): an overlay on
# config/config.yaml (Snakemake merges it over the default: dicts key by key, a
# list replaces the list; a null removes a key the schema marks x-removable), so only what
# differs is here. The tests load it with powderbed.fidelity.load_config.
fidelity: quick             # every knob is also set below, for this tiny scene
# the tests run it each in a work directory of its own (`--directory`), under
# the default's root name: the plans and tables they check name results/...
results: results
contact:
  timestep_fraction: 0.1
domain:
  width: 5.0
  bed_length: 10.0
bed:
  thickness: 6.0
  ke_per_body: 1.0e-13
  max_settle_time: 0.05
  seeds: [4242, 4243]
spreading:
  gap: 3.0
  travel_beyond_bed: 1.0
  settle_time: 0.001       # short: the hold decks run, the tests stay fast
blade:
  top: 12.0
  sphere_diameter: 1.0
  sphere_spacing: 0.5
  straight_edge_thickness: 1.0
roller:
  radius: 5.0
  angular_velocity: 100.0
sweep:                      # at 0.5 m/s: half the steps of 0.25 for every rod run of the suite
  - {n_s: 2.0, a_s: 4.0, b_s: 4.0, velocity: 0.5}
  - {n_s: 5.0, a_s: 4.0, b_s: 4.0, velocity: 0.5}
analysis:
  box:
    y: [2.0, 8.0]
    depth_below_surface: 0.0
  height_samples: 1000
run:
  ranks_bed: 1

shear:                      # 27 rods, one jammed and one flowing phi, two rates
  lattice: 3
  volume_fractions: [0.4, 0.62]
  shear_rates: [2000.0, 8000.0]
  strain: 1.0
  seed: 3

grains:
  sizes:                    # the first two grains only
    grain3: null
    grain4: null
    grain5: null
    grain6: null
  cells: 20                 # stair-step cells per direction of each bounding box
  smoothing: 8.0            # S_F of the molecule files, the quick level's: 3 spheres a grain at 20 cells (7 at 5.0)

grain_study:
  bed: {thickness: 6.0}     # as the rods': a quarter fewer grains than the default's 8 D
  spreading: {gap: 4.0, settle_time: 0.001}
  analysis: {box: {y: [1.0, 7.0], depth_below_surface: 0.0}}
  velocities: [0.4]         # one V: the sweep over V is drawn from synthetic tables (tests/test_workflow_plans.py)
  seeds: [1, 2]

tradeoff:                   # the tradeoff target on the tiny scene: a bed knob, a blade knob, the box
  seeds: [1]                # one replicate: the plumbing is tested here, the statistics in test_tradeoff.py
  case: {n_s: 5.0, a_s: 4.0, b_s: 4.0, velocity: 0.5}
  reference:                # the timestep, the box, the blade's spacing; the default's other knobs removed
    analysis.box.y: [2.0, 8.0]
    domain.width: null
    domain.bed_length: null
    analysis.box.depth_below_surface: null
    blade.sphere_diameter: null
    bed.ke_per_body: null
  cheaper:
    analysis.box.y: [[3.0, 7.0]]
    blade.sphere_spacing: [0.75]
    domain.width: null
    domain.bed_length: null
    bed.ke_per_body: null
  smoothing: [3.0, 5.0]

paper_claims: null          # the paper's blades (b_s 10 D) stand above the test scene's top; tests plan the default's

scene_study:                # planned and tabled from synthetic runs in the tests; not run
  lengths: [10.0, 20.0]
  scenes:
    smooth: {}
    rough: {domain.floor: rough}
    dam: {spreading.dam_height: 2.0}   # the gap less one D
  velocities: [0.25]
  blades:
    - {n_s: 5.0, a_s: 4.0, b_s: 4.0}
  seeds: [1, 2]
  grains:                   # the grain study's: its blade (the default's, a_s = 100 D) and the roller
    lengths: [8.0, 16.0]
    scenes: [smooth, rough]
    seeds: [1, 2]
