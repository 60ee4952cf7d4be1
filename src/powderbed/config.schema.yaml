$schema: "https://json-schema.org/draft/2020-12/schema"
# The one home of every config key: its type and bounds (checked before any
# job starts), its meaning (`description`, with the paper's reference where
# there is one), its unit (`x-unit`: "[D]" is a length in sphere diameters,
# material.sphere_diameter; "-" is dimensionless) and, for the fidelity knobs,
# the range the stability tests cover (`x-covered: [lo, hi]`, refused outside
# it by powderbed.fidelity, which reads it from here). A null removes a key
# only where `x-removable: true` says so (on the key, or on a map's
# `additionalProperties` for each of its entries): powderbed.fidelity.drop_unset
# refuses any other, naming the key. config/README.md's
# tables are generated from this file (python -m powderbed.config_reference);
# the defaults are config/config.yaml's, the knobs' values config/fidelity.yaml's.
description: powderbed configuration
type: object
additionalProperties: false
required: [results, fidelity, material, contact, rods, domain, bed, spreading, blade,
           roller, sweep, analysis, run, active_window, shear, grains, grain_study]

definitions:
  positive: {type: number, exclusiveMinimum: 0}
  positive_list:
    type: array
    minItems: 1
    items: {type: number, exclusiveMinimum: 0}
  gap:
    description: lowest point of a spreader above the wall [D]; below one diameter no layer forms
    type: number
    minimum: 1
  range:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number}

properties:
  results:
    description: >-
      the folder every output of the config goes under, relative to the working
      directory or absolute: `results` for config/config.yaml alone; with overlays
      (`--configfile`), unless one sets it, `results/NAME`, NAME the overlays' file
      names joined by `+` (results/paper for config/paper.yaml), so that two configs
      never write, resume or discard one run's folder. An overlay whose runs are the
      default's own sets `results: results` (config/scene_study.yaml). A root
      results/NAME must not be one of the default's own folders (beds, spreading, ...)
    x-unit: "-"
    type: string
    pattern: '^(?!.*(^|/)\.\.(/|$))[^\s]*[^/\s]$'
  fidelity:
    description: >-
      the level of `config/fidelity.yaml` that sets every knob the config does not set
      itself (the table of levels above)
    x-unit: "-"
    type: string

  material:
    description: the material of the bodies
    type: object
    additionalProperties: false
    required: [sphere_diameter, density, gravity]
    properties:
      sphere_diameter:
        description: >-
          D_sph, diameter of the spheres that make up the rods (Table 1: 1e-4); the unit
          [D] of every length marked so
        x-unit: m
        $ref: "#/definitions/positive"
      density:
        description: "particle density, PEEK (Table 1: 1300)"
        x-unit: kg/m3
        $ref: "#/definitions/positive"
      gravity:
        description: gravitational acceleration, along -z
        x-unit: m/s2
        type: number
        minimum: 0

  contact:
    description: the contact model of every pair of bodies and of the walls (Eq. 1-5)
    type: object
    additionalProperties: false
    required: [k_n, restitution, kt_over_kn, gammat_over_gamman, friction, rolling_friction,
               timestep_fraction]
    properties:
      k_n:
        description: normal spring constant kappa_n (Eq. 1, 4; 1500)
        x-unit: N/m
        $ref: "#/definitions/positive"
      restitution:
        description: >-
          coefficient of restitution E; the normal damping of every contact follows from it
          and the contact's effective mass by Eq. 5 (0.5)
        x-unit: "-"
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      kt_over_kn:
        description: kappa_t / kappa_n (2/7)
        x-unit: "-"
        type: number
        minimum: 0
      gammat_over_gamman:
        description: gamma_t / gamma_n (1/2)
        x-unit: "-"
        type: number
        minimum: 0
      friction:
        description: Coulomb friction mu_c, particle-particle, particle-wall and particle-blade (0.5)
        x-unit: "-"
        type: number
        minimum: 0
      rolling_friction:
        description: rolling friction mu_r (Eq. 3), bottom wall only (0.005)
        x-unit: "-"
        type: number
        minimum: 0
      timestep_fraction:
        description: >-
          dt / t_c, with t_c the collision time of the two lightest bodies (a fidelity knob;
          the paper does not give its timestep)
        x-unit: "-"
        $ref: "#/definitions/positive"
        # energy bounded in an undamped gas at the edge (tests/test_stability.py);
        # the edge is powderbed.dem.contact.MAX_TIMESTEP_FRACTION (a test checks they agree)
        x-covered: [1.0e-3, 0.1]

  rods:
    description: the rod mix of the sweep and of the jamming study
    type: object
    additionalProperties: false
    required: [overlap, aspect_ratios, fractions]
    properties:
      overlap:
        description: overlap l of neighbouring spheres in a rod (0.5)
        x-unit: "[D]"
        type: number
        minimum: 0
        exclusiveMaximum: 1
      aspect_ratios:
        description: >-
          A_r of each rod type; each must need a whole number of spheres (1.5, 2.0, 2.5 -> 2,
          3, 4 spheres)
        x-unit: "-"
        type: array
        minItems: 1
        items: {type: number, minimum: 1}
      fractions:
        description: number fraction of each rod type, same order, summing to 1 (0.5, 0.3, 0.2)
        x-unit: "-"
        type: array
        minItems: 1
        items: {type: number, minimum: 0}

  domain:
    description: the rod sweep's simulation box (both keys are fidelity knobs)
    type: object
    additionalProperties: false
    required: [width, bed_length, floor]
    properties:
      width:
        description: "L_x, the periodic width (paper: 24.6; a fidelity knob)"
        x-unit: "[D]"
        $ref: "#/definitions/positive"
        # the narrowest periodic width a test spreads (grain scenes); the paper's is 24.6
        x-covered: [4.0, 50.0]
      bed_length:
        description: "length along y of the poured bed (paper: 400; a fidelity knob)"
        x-unit: "[D]"
        $ref: "#/definitions/positive"
        # the shortest poured bed of a test; the paper's is 400
        x-covered: [8.0, 800.0]
      floor:
        description: >-
          what the bed lies on: `smooth`, the paper's wall with rolling friction; `rough`, a
          layer of fixed spheres of D on it (powderbed.dem.base), whose top (1 D up) the gap
          and the dam then count from
        x-unit: "-"
        enum: [smooth, rough]

  bed:
    description: the poured bed (rainfall) the spreaders spread
    type: object
    additionalProperties: false
    required: [thickness, packing_guess, pour_velocity, ke_per_body, check_interval,
               max_settle_time, seeds]
    properties:
      thickness:
        description: delta_init, target thickness of the poured bed (10); sets the number of bodies
        x-unit: "[D]"
        $ref: "#/definitions/positive"
      packing_guess:
        description: solid fraction used to turn `bed.thickness` into a number of bodies
        x-unit: "-"
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 0.75
      pour_velocity:
        description: downward speed of the bodies when the rain starts
        x-unit: m/s
        type: number
        minimum: 0
      ke_per_body:
        description: >-
          the bed is settled once the mean kinetic energy (translational + rotational) per
          body is below this (a fidelity knob)
        x-unit: J
        $ref: "#/definitions/positive"
        # mean kinetic energy per body below which a bed counts as settled; the
        # stability tests pour at the upper end (tests/test_stability.py)
        x-covered: [1.0e-16, 1.0e-12]
      check_interval:
        description: simulated time between checks of the settling criterion
        x-unit: s
        $ref: "#/definitions/positive"
      max_settle_time:
        description: the rainfall fails (with the reason in its log) if not settled by then
        x-unit: s
        $ref: "#/definitions/positive"
      seeds:
        description: >-
          one poured bed per seed (the seed of the random cloud its rain starts from): every
          blade of the rod sweep, the straight edge included, runs on every bed, and the
          spread over the beds is the interval of each phi_s and of each difference
        x-unit: "-"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}

  spreading:
    description: what both spreaders share
    type: object
    additionalProperties: false
    required: [gap, start_clearance, travel_beyond_bed, settle_time, dam_height]
    properties:
      gap:
        description: >-
          delta_blade, a spreader's lowest point above the bottom wall (5), the rod sweep's;
          at least 1
        x-unit: "[D]"
        $ref: "#/definitions/gap"
      start_clearance:
        description: >-
          a spreader's front edge starts this far behind the rearmost bed sphere that reaches
          above the gap
        x-unit: "[D]"
        type: number
        minimum: 0
      travel_beyond_bed:
        description: >-
          a spreader stops when the last of it that touches the layer (the blade's back edge,
          the roller's lowest point) is this far past the bed's end
        x-unit: "[D]"
        type: number
        minimum: 0
      settle_time:
        description: >-
          then it stands still this long before the bed is dumped: the layer it has just left
          is still moving when it stops (docs/model.md; 0: dump at once)
        x-unit: s
        type: number
        minimum: 0
      dam_height:
        description: >-
          a wall across the bed's far end, from the floor up to this height (0: none), as
          MercuryDPM's spreading drivers end theirs: the bed's bottom cannot slide off the end;
          at most the gap less one D, so that a sphere passes between it and the spreader
        x-unit: "[D]"
        type: number
        minimum: 0

  blade:
    description: the blade, made of spheres on its super-ellipse profile (Eq. 6)
    type: object
    additionalProperties: false
    required: [top, sphere_diameter, sphere_spacing, straight_edge_thickness]
    properties:
      top:
        description: >-
          height of the blade's top edge above the wall (the paper's h_s >> b_s): the heap
          must not spill over it; above gap + b_s of every blade run
        x-unit: "[D]"
        $ref: "#/definitions/positive"
      sphere_diameter:
        description: diameter of the spheres that make up the blade surface (a fidelity knob)
        x-unit: "[D]"
        $ref: "#/definitions/positive"
        # the coarsest and the finest blade a test builds
        x-covered: [0.5, 2.0]
      sphere_spacing:
        description: >-
          their spacing along the profile and across x; below `blade.sphere_diameter` (a
          fidelity knob)
        x-unit: "[D]"
        $ref: "#/definitions/positive"
        # the coarsest and the finest blade a test builds
        x-covered: [0.25, 1.0]
      straight_edge_thickness:
        description: >-
          thickness of the straight-edge blade, the baseline every sweep blade is compared
          with: a flat vertical plate with a square bottom edge at the gap (Eq. 6's
          n_s -> infinity, a_s = b_s = half this); it runs at every velocity of the sweep
        x-unit: "[D]"
        $ref: "#/definitions/positive"

  roller:
    description: the counter-rotating roller of the grain study (Fig. 11)
    type: object
    additionalProperties: false
    required: [radius, angular_velocity]
    properties:
      radius:
        description: radius of the counter-rotating roller; at least `grain_study.spreading.gap`
        x-unit: "[D]"
        $ref: "#/definitions/positive"
      angular_velocity:
        description: >-
          spin about +x while the roller travels along +y: >= 0, counter-rotating (front face
          moving up, lowest point moving forward at V + omega R); a negative value (rolling
          like a wheel) is refused
        x-unit: rad/s
        type: number

  sweep:
    description: the rod sweep as a table, one row per blade run `{n_s, a_s, b_s, velocity}`
    x-unit: table
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [n_s, a_s, b_s, velocity]
      properties:
        n_s:
          description: super-ellipse exponent n_s (Eq. 6)
          x-unit: "-"
          $ref: "#/definitions/positive"
        a_s:
          description: half thickness a_s (Eq. 6)
          x-unit: "[D]"
          $ref: "#/definitions/positive"
        b_s:
          description: head height b_s (Eq. 6)
          x-unit: "[D]"
          $ref: "#/definitions/positive"
        velocity:
          description: translational velocity V of the blade
          x-unit: m/s
          $ref: "#/definitions/positive"

  analysis:
    description: the measurement of a spread layer
    type: object
    additionalProperties: false
    required: [box, height_samples, objective]
    properties:
      objective:
        description: >-
          the measure every ranking of spreaders is by: the sweep's summary, its intervals and
          Holm p, the optimum, Fig. 6, the sweep gallery, the README's tables and the paper's
          claims (docs/model.md, "The layer measures"). phi_s is the box's interior packing,
          phi_s_gap the paper's box with its top at the gap, phi_layer_gap the deposited packing
          (solid per unit area over the gap); `_bed` over the whole bed less 2 D at each end
        x-unit: "-"
        enum: [phi_s, phi_s_lifted, phi_s_gap, phi_s_gap_bed, phi_layer_gap, phi_layer_gap_bed]
      box:
        description: the Voronoi measurement box of the rod sweep
        type: object
        additionalProperties: false
        required: [y, depth_below_surface]
        properties:
          y:
            description: >-
              the measurement box along the bed, away from its ends (the box spans the full
              width in x); inside the spread layer (a fidelity knob)
            x-unit: "[D]"
            $ref: "#/definitions/range"
            # the Voronoi measurement box along the bed (lower and upper end): the longest bed
            x-covered: [0.0, 800.0]
          depth_below_surface:
            description: >-
              the box reaches from the wall to this far below the mean surface height: Voronoi
              cells next to free space stretch into it, so bodies at the surface must stay out;
              a body counts when every sphere centre is inside (a fidelity knob)
            x-unit: "[D]"
            type: number
            minimum: 0
            # how far below the mean surface the box's top lies (its bottom is the wall)
            x-covered: [0.0, 3.0]
      height_samples:
        description: number of surface heights for epsilon (Eq. 11; 5000)
        x-unit: "-"
        type: integer
        minimum: 100

  run:
    description: how the DEM jobs run
    type: object
    additionalProperties: false
    required: [ranks_bed, ranks_spreading, ranks_shear, thermo_interval, checkpoint_steps, snapshots]
    properties:
      ranks_bed:
        description: MPI ranks of the rainfall (the bed is a single job)
        x-unit: "-"
        type: integer
        minimum: 1
      ranks_spreading:
        description: MPI ranks of each spreading run (runs go side by side)
        x-unit: "-"
        type: integer
        minimum: 1
      ranks_shear:
        description: MPI ranks per shear-flow run
        x-unit: "-"
        type: integer
        minimum: 1
      thermo_interval:
        description: simulated time between thermo lines in the LAMMPS logs
        x-unit: s
        $ref: "#/definitions/positive"
      snapshots:
        description: >-
          frames each spreading run of the sweep and the grain study dumps along the way
          (`frames/frame.{step}.dump`, evenly over its steps), drawn beside its snapshot as a strip
          of side views of the heap moving (`frames.png`); 0 writes none, so the main job's cost
          does not change. Changing it re-runs the spreading runs (their outputs change)
        x-unit: "-"
        type: integer
        minimum: 0
      throughputs:
        description: >-
          a finished run's `results/tables/throughputs.json` (its measured atom-steps per
          core-second and beds, written by the cost model): each DEM job then requests the
          walltime the cost model predicts for it, twice its core-hours over its ranks (the
          SLURM profile's `runtime`); null: the profile's fixed runtimes
        x-unit: path
        type: string
        x-removable: true
      checkpoint_steps:
        description: >-
          a bed, spreading or shear run is cut into segments this long, each ending with a restart
          file in the run's `checkpoint/` folder; a killed run resumes from the last one and
          repeats the uninterrupted run digit for digit; 0 writes none. A spreading run is also
          cut where its pass ends (the pass and the settle are two segments). The default (10^6)
          is longer than any default bed, pass or shear run, so only long runs (the paper's,
          10^5) are cut further. Changing it re-runs the DEM jobs: a run cut elsewhere is another
          realisation of the same flow
        x-unit: steps
        type: integer
        minimum: 0

  active_window:
    description: >-
      bodies at rest leave a spreading run's integration (powderbed.dem.window): at each regroup,
      `interval` apart, a body at rest for `rest_time`, farther than `margin` from every moving
      body and outside the spreader's reach is frozen (exactly still, its pairs with other frozen
      bodies dropped); it thaws at the first regroup that finds something moving within the
      margin. Each run's `frozen_hits` (contacts of a frozen body with a moving one above
      `hit_weights` of its weight) must be 0. With it on, a spreading run's segments end at the
      regroups instead of every `run.checkpoint_steps`
    type: object
    additionalProperties: false
    required: [enabled, rest_speed, rest_time, margin, ahead, interval, hit_weights, early_end,
               early_end_margin]
    properties:
      enabled:
        description: >-
          off until its validation (benchmarks/bench_active_window.py, docs/performance.md)
          shows it gives the same beds; on re-runs every spreading run
        x-unit: "-"
        type: boolean
      rest_speed:
        description: >-
          a body is at rest while its fastest sphere is slower than this and none moved farther
          than this times the time since the last regroup: 1 % of the slowest spreader speed of
          the paper (0.03 m/s is 3 %), and what a sphere of the settled layer still has a few ms
          after the pass (benchmarks/bed_motion.py at 429d18c)
        x-unit: m/s
        $ref: "#/definitions/positive"
      rest_time:
        description: >-
          how long a body must have been at rest before it freezes: two regroups, so a body
          stopped for one instant by a collision is not taken for resting
        x-unit: s
        minimum: 0
        type: number
      margin:
        description: >-
          nothing freezes, and every frozen body thaws, within this of a moving body's sphere
          (surface to surface): what a body at the heap's fastest speed (about 0.3 m/s, a fall
          from the top of the heap) crosses in two intervals, so it cannot reach a frozen body
          before the next regroup
        x-unit: "[D]"
        $ref: "#/definitions/positive"
      ahead:
        description: >-
          nothing freezes within this ahead of the spreader's front (beyond what it travels in
          one interval): how far ahead of the blade the bed is pushed. On the smooth floor that is
          the whole bed: a 96 D bed moves 14-50 D ahead of the blade and then all of it
          (benchmarks/bed_motion.py at 429d18c), and a body frozen 26 D ahead was pressed by the creeping bed
          with 25 of its weights (docs/performance.md, "The active window")
        x-unit: "[D]"
        minimum: 0
        type: number
      interval:
        description: >-
          simulated time between two regroups, each a checkpoint (a LAMMPS process per segment):
          short enough that `margin` covers what moves meanwhile
        x-unit: s
        $ref: "#/definitions/positive"
      hit_weights:
        description: >-
          a contact between a frozen body and a moving one (or the blade) counts as a hit above
          this many weights of the frozen body: a resting neighbour presses with about one weight
        x-unit: "-"
        $ref: "#/definitions/positive"
      early_end:
        description: >-
          a run whose bed matters only in its measurement box (phi_s, epsilon, the layer) ends at
          the first regroup where every body reaching into the box is frozen and the spreader's
          rear is `early_end_margin` past the box's far end, instead of after its pass and settle;
          its n_overflow then counts only what had left the bed by then. Off until validated on
          its own (benchmarks/bench_active_window.py --early-end)
        x-unit: "-"
        type: boolean
      early_end_margin:
        description: >-
          how far past the box's far end the spreader's rear must be before an early end: the
          layer it has just left is still moving a few D behind it (benchmarks/bed_motion.py at 429d18c:
          at rest from 4-6 D behind the blade's lowest point on a 96 D bed)
        x-unit: "[D]"
        minimum: 0
        type: number

  grains:
    description: realistic grains from SEM images (Section 4.1)
    type: object
    additionalProperties: false
    required: [sizes, cells, smoothing, profile, radii, smoothing_report]
    properties:
      sizes:
        description: >-
          one entry per grain: its name (the image `resources/sem/{name}.png` or `.tif`, or
          `resources/stl/{name}.stl`) and its largest extent (default 1.75-2.25e-4, as long
          as the rods: see the main README)
        x-unit: m
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9]+$"}
        # an overlay keeps some of the default's grains (the test scene two)
        additionalProperties: {$ref: "#/definitions/positive", x-removable: true}
      cells:
        description: >-
          stair-step cells per direction of each grain's bounding box (n; 50 in the paper, at
          least 10: below 10 a grain is not resolved)
        x-unit: "-"
        type: integer
        minimum: 10
      smoothing:
        description: smoothing factor S_F of the molecule files (5 in the paper; a fidelity knob)
        x-unit: "-"
        $ref: "#/definitions/positive"
        # S_F of the grains' multi-sphere approximation: 1 is the finest (hundreds of
        # spheres; the stability tests pour grains at it)
        x-covered: [1.0, 10.0]
      depth_maps:
        description: >-
          the scale of each grain whose measured height map (16-bit TIFF or PNG, .npy or .csv:
          the height of its top above the substrate per pixel, 0 off the grain) lies in
          `resources/depth/{name}.*`: `pixel_size` (m between pixels) and `height_scale` (m per
          unit of the map); its grain is meshed at that scale, so its `sizes` entry must match it
          within 2 %
        x-unit: m
        type: object
        propertyNames: {pattern: "^[A-Za-z0-9]+$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [pixel_size, height_scale]
          properties:
            pixel_size: {$ref: "#/definitions/positive"}
            height_scale: {$ref: "#/definitions/positive"}
      profile:
        description: >-
          the depth the single-image reconstruction gives an SEM image's grain, from its
          silhouette: `flat_top` (a table whose rounded rim rises over the outer half of the
          way to the deepest point, as an impact-milled fragment lying on a facet) or `dome`
          (rising all the way, as a rounded grain); both 0.6 times the grain's half width
          deep, brighter regions up to 20 % higher
        x-unit: "-"
        enum: [flat_top, dome]
      radii:
        description: >-
          the molecule files' sphere radii: `fitted` (S_F picks the spheres, then each radius,
          between R_ca + w/2 and the covering one, leaves the fewest cells wrong, so the union
          keeps the grain's volume and shape) or `covering` (the paper's R_ca + S_F w/2, a union
          10-40 % larger than the grain at S_F 3-5)
        x-unit: "-"
        enum: [fitted, covering]
      smoothing_report:
        description: S_F values whose MSA sphere counts are reported and drawn in Fig. 9 (1, 3, 5)
        x-unit: "-"
        type: array
        minItems: 1
        items: {type: number, minimum: 1}

  shear:
    description: "the jamming study (Section 3.1, Fig. 5): simple shear of the rod mix, Lees-Edwards boundaries"
    type: object
    additionalProperties: false
    required: [lattice, volume_fractions, shear_rates, strain, sample_strain, bond_stiffness,
               initial_velocity, seed]
    properties:
      lattice:
        description: >-
          rods per side of the starting cubic lattice: N_p = lattice^3 (Section 3.1: 20), in
          the 0.5/0.3/0.2 mix of `rods` (a fidelity knob)
        x-unit: "-"
        type: integer
        minimum: 1
        # rods per side of the shear study's lattice: 27 to 27,000 rods (the test
        # scene's 3 to beyond the paper's 20)
        x-covered: [3, 30]
      volume_fractions:
        description: >-
          phi of the runs (each compressed to from the lattice); at or above 0.64 (random
          close packing) refused
        x-unit: "-"
        $ref: "#/definitions/positive_list"
      shear_rates:
        description: gamma-dot of the runs; refused where the strain per timestep gamma-dot dt exceeds 1e-3
        x-unit: 1/s
        $ref: "#/definitions/positive_list"
      strain:
        description: shear strain of each run after the compression (the steady state is found in it)
        x-unit: "-"
        $ref: "#/definitions/positive"
      sample_strain:
        description: shear strain between two stress samples (Eq. 7)
        x-unit: "-"
        $ref: "#/definitions/positive"
      bond_stiffness:
        description: >-
          normal and shear stiffness of the bonds holding a rod's spheres together (>= 1:
          bonds softer than a contact bend a rod as much as its contacts overlap; the timestep
          shrinks as 1/sqrt of it)
        x-unit: "[k_n]"
        type: number
        minimum: 1
      initial_velocity:
        description: standard deviation of each rod's random velocity components on the lattice
        x-unit: "[gamma-dot D_eqv]"
        type: number
        minimum: 0
      seed:
        description: seed of the lattice's orientations, rod order and velocities
        x-unit: "-"
        type: integer
        minimum: 0

  grain_study:
    description: >-
      Section 4.2, Fig. 11: roller vs optimised blade, grains 1-6 in equal numbers; its own
      domain, and its bed's thickness, gap, settle and box under the rod scene's own key names
      (`bed.thickness`, `spreading.gap`, ...), everything else from the same sections as the
      rod sweep
    type: object
    additionalProperties: false
    required: [domain, bed, spreading, analysis, blade, velocities, seeds]
    properties:
      domain:
        description: the grain study's simulation box
        type: object
        additionalProperties: false
        required: [width, bed_length, floor]
        properties:
          width:
            description: L_x of the grain study's scene (Fig. 11), periodic
            x-unit: "[D]"
            type: number
            minimum: 4
          bed_length:
            description: its poured bed's length
            x-unit: "[D]"
            $ref: "#/definitions/positive"
          floor:
            description: what its bed lies on (as `domain.floor`)
            x-unit: "-"
            enum: [smooth, rough]
      bed:
        description: its bed (the rod bed's `bed` keys it sets; the others are the rods')
        type: object
        additionalProperties: false
        required: [thickness]
        properties:
          thickness:
            description: >-
              its bed's target thickness (as `bed.thickness`; `bed.packing_guess` turns it
              into a number of grains)
            x-unit: "[D]"
            $ref: "#/definitions/positive"
      spreading:
        description: its spreading (the `spreading` keys it sets; the others are the rods')
        type: object
        additionalProperties: false
        required: [gap, settle_time]
        properties:
          gap:
            description: lowest point of both spreaders above the wall (as `spreading.gap`)
            x-unit: "[D]"
            $ref: "#/definitions/gap"
          settle_time:
            description: >-
              its spreaders stand still this long after the pass (as `spreading.settle_time`;
              the grains' layer comes to rest later than the rods')
            x-unit: s
            type: number
            minimum: 0
      analysis:
        description: its measurement (the `analysis` keys it sets; the others are the rods')
        type: object
        additionalProperties: false
        required: [box]
        properties:
          box:
            description: its measurement box (as `analysis.box`)
            type: object
            additionalProperties: false
            required: [y, depth_below_surface]
            properties:
              y:
                description: its measurement box along the bed
                x-unit: "[D]"
                $ref: "#/definitions/range"
              depth_below_surface:
                description: >-
                  its box top below the mean surface (the synthetic grains lie flat, about
                  0.8 D thick, so less than for rods)
                x-unit: "[D]"
                type: number
                minimum: 0
      blade:
        description: >-
          the optimised blade (the paper's 5, 100 D, 50 D); a_s and b_s are multiplied by
          `bed_length / 400` where the bed is shorter than the paper's L_y = 400 D
        type: object
        additionalProperties: false
        required: [n_s, a_s, b_s]
        properties:
          n_s:
            description: its super-ellipse exponent n_s (Eq. 6)
            x-unit: "-"
            $ref: "#/definitions/positive"
          a_s:
            description: its half thickness a_s (Eq. 6), before the scaling
            x-unit: "[D]"
            $ref: "#/definitions/positive"
          b_s:
            description: its head height b_s (Eq. 6), before the scaling
            x-unit: "[D]"
            $ref: "#/definitions/positive"
      velocities:
        description: V of both spreaders (the paper's lowest is 0.03)
        x-unit: m/s
        $ref: "#/definitions/positive_list"
      seeds:
        description: >-
          one poured bed per seed; each (spreader, V) runs on every bed, and the spread over
          seeds is Fig. 11's error bars
        x-unit: "-"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}

  tradeoff:
    description: >-
      the `tradeoff` target: what each fidelity knob costs in accuracy (optional section:
      without it there is no `tradeoff` target)
    type: object
    additionalProperties: false
    required: [seeds, case, reference, cheaper, smoothing]
    properties:
      seeds:
        description: >-
          replicate beds of every setting, whose spread is the noise a change is measured
          against
        x-unit: "-"
        type: array
        minItems: 1
        items: {type: integer}
      case:
        description: the reference blade run
        type: object
        additionalProperties: false
        required: [n_s, a_s, b_s, velocity]
        properties:
          n_s:
            description: its super-ellipse exponent n_s (Eq. 6)
            x-unit: "-"
            $ref: "#/definitions/positive"
          a_s:
            description: its half thickness a_s (Eq. 6)
            x-unit: "[D]"
            $ref: "#/definitions/positive"
          b_s:
            description: its head height b_s (Eq. 6)
            x-unit: "[D]"
            $ref: "#/definitions/positive"
          velocity:
            description: its velocity V
            x-unit: m/s
            $ref: "#/definitions/positive"
      reference:
        description: >-
          every measured knob at the most accurate value the machine affords (the knobs of
          the fidelity levels but `grains.smoothing` and `shear.lattice`)
        x-unit: knob values
        type: object
        # an overlay drops the default's knobs its scene does not measure
        additionalProperties: {x-removable: true}
      cheaper:
        description: >-
          each knob alone at these values, every other at the reference; a setting that
          changes the timestep, domain or settling pours its own beds, one of the blade only
          re-runs on the reference beds, one of the measurement box re-analyses the reference
          runs
        x-unit: "knob: list"
        type: object
        additionalProperties: {type: array, minItems: 1, x-removable: true}
      smoothing:
        description: >-
          S_F values of the MSA knob, measured on the first grain without DEM (spheres per
          grain against the volume and inertia errors of their union); the finest is its
          reference
        x-unit: "-"
        $ref: "#/definitions/positive_list"

  scene_study:
    description: >-
      the `scene_study_rods` target, the scene study: the blades on beds of each length and
      scene, against the longest bed in the reference scene (optional section: without it
      there is no `scene_study_rods` target)
    type: object
    additionalProperties: false
    required: [lengths, scenes, reference_scene, velocities, blades, seeds, snapshots]
    properties:
      snapshots:
        description: >-
          frames each of the study's runs dumps along the way, as `run.snapshots`
          (`frames/frame.{step}.dump`, evenly over its steps): the heap's height as its front crosses the box, and how far
          the bed's bottom layer moved before the blade reached it, are measured on them.
          The more frames, the closer the frame to the crossing (the heap's front moves
          about bed_length / frames between two)
        x-unit: "-"
        type: integer
        minimum: 10
      lengths:
        description: >-
          bed lengths at the default width; `analysis.box.y` scales with length /
          `domain.bed_length`, the bed's thickness, the gap and the blades stay
        x-unit: "[D]"
        $ref: "#/definitions/positive_list"
      scenes:
        description: >-
          named scenes, each a set of overrides of the rod scene's domain, bed and spreading
          keys (dotted: `domain.floor: rough`, `spreading.dam_height: 3.0`; {} for none)
        x-unit: knob values
        type: object
        minProperties: 1
        additionalProperties: {type: object, x-removable: true}
      reference_scene:
        description: the name of the reference scene (of `scenes`), with the longest bed
        x-unit: "-"
        type: string
      velocities:
        description: V of every blade on every bed
        x-unit: m/s
        $ref: "#/definitions/positive_list"
      blades:
        description: the blades compared on every bed and at every V, besides the straight edge
        x-unit: table
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [n_s, a_s, b_s]
          properties:
            n_s:
              description: its super-ellipse exponent n_s (Eq. 6)
              x-unit: "-"
              $ref: "#/definitions/positive"
            a_s:
              description: its half thickness a_s (Eq. 6)
              x-unit: "[D]"
              $ref: "#/definitions/positive"
            b_s:
              description: its head height b_s (Eq. 6)
              x-unit: "[D]"
              $ref: "#/definitions/positive"
      seeds:
        description: replicate beds of every length and scene; every blade runs on each
        x-unit: "-"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}
      grains:
        description: >-
          the `scene_study_grains` target, the grain study's scene study: the grain study's
          blade as configured (`grain_study.blade`, not scaled with the bed) and the roller on
          grain beds of each length and scene, at the study's velocities, against the longest
          bed in `reference_scene` (optional: without it there is no such target)
        type: object
        additionalProperties: false
        required: [lengths, scenes, seeds, blade_top]
        properties:
          lengths:
            description: >-
              bed lengths at `grain_study.domain.width`; `grain_study.analysis.box.y` scales
              with length / `grain_study.domain.bed_length`, the bed's thickness and the gap stay
            x-unit: "[D]"
            $ref: "#/definitions/positive_list"
          scenes:
            description: names of `scene_study.scenes` the grain beds are poured and spread on
            x-unit: "-"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string}
          seeds:
            description: replicate beds of every length and scene; blade and roller run on each
            x-unit: "-"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 1}
          blade_top:
            description: >-
              `blade.top` of the study's blade: above floor + gap + `grain_study.blade.b_s`
              (the paper's b_s = 50 D)
            x-unit: "[D]"
            $ref: "#/definitions/positive"

  paper_claims:
    x-removable: true
    description: >-
      the `paper_claims` target: the paper's Fig. 6 claims (powderbed.claims), each answered
      on `analysis.objective` over replicate beds, paired by bed, with Holm's adjustment over
      each claim's comparisons. Its runs are the scene study's on the default's bed length
      (needs `scene_study`; optional section: without it there is no such target)
    type: object
    additionalProperties: false
    required: [claims, scene, seeds, velocity, same_bound]
    properties:
      claims:
        description: >-
          ids of powderbed.claims.PAPER_CLAIMS to answer: 1 (wider is better for n_s >= 1),
          2 (the reverse at n_s 0.5), 3 (phi_s rises with n_s), 4a (no b_s dependence at
          n_s 5), 4b (n_s 5 the optimum over 7.5-15), 5a-5c (the optimum against the straight
          edge, each against the paper's 0.58 and 0.40)
        x-unit: "-"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
      scene:
        description: the `scene_study.scenes` name of the claims' scene
        x-unit: "-"
        type: string
      seeds:
        description: the replicate beds every blade of the claims runs on
        x-unit: "-"
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 1}
      more_seeds:
        description: >-
          further beds for some claims, by claim id: each blade of the claim runs on them
          too (beds added where `seeds` left the claim unresolved; {} for none)
        x-unit: "claim: list"
        type: object
        additionalProperties:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: integer, minimum: 1}
      velocity:
        description: V of every blade of the claims
        x-unit: m/s
        $ref: "#/definitions/positive"
      same_bound:
        description: >-
          a claim of no dependence, or of the paper's value, holds where each 95 % interval
          lies within +/- this of 0
        x-unit: "-"
        $ref: "#/definitions/positive"
