$schema: "https://json-schema.org/draft/2020-12/schema"
description: powderbed configuration (units in config/README.md)
type: object
additionalProperties: false
required: [fidelity, material, contact, rods, domain, bed, spreading, blade,
           roller, sweep, analysis, run, shear, grains, grain_study]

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
  fidelity:
    description: the level of config/fidelity.yaml that sets every knob the config does not set itself
    type: string
  material:
    type: object
    additionalProperties: false
    required: [sphere_diameter, density, gravity]
    properties:
      sphere_diameter: {$ref: "#/definitions/positive"}
      density: {$ref: "#/definitions/positive"}
      gravity: {type: number, minimum: 0}

  contact:
    type: object
    additionalProperties: false
    required: [k_n, restitution, kt_over_kn, gammat_over_gamman, friction, rolling_friction,
               timestep_fraction]
    properties:
      k_n: {$ref: "#/definitions/positive"}
      restitution: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      kt_over_kn: {type: number, minimum: 0}
      gammat_over_gamman: {type: number, minimum: 0}
      friction: {type: number, minimum: 0}
      rolling_friction: {type: number, minimum: 0}
      # the ranges of the fidelity knobs (timestep_fraction, width, bed_length,
      # ke_per_body, the blade's spheres, smoothing, lattice) are checked by
      # powderbed.fidelity against what the stability tests cover
      timestep_fraction: {$ref: "#/definitions/positive"}

  rods:
    type: object
    additionalProperties: false
    required: [overlap, aspect_ratios, fractions]
    properties:
      overlap: {type: number, minimum: 0, exclusiveMaximum: 1}
      aspect_ratios: {type: array, minItems: 1, items: {type: number, minimum: 1}}
      fractions: {type: array, minItems: 1, items: {type: number, minimum: 0}}

  domain:
    type: object
    additionalProperties: false
    required: [width, bed_length]
    properties:
      width: {$ref: "#/definitions/positive"}
      bed_length: {$ref: "#/definitions/positive"}

  bed:
    type: object
    additionalProperties: false
    required: [thickness, packing_guess, pour_velocity, ke_per_body, check_interval,
               max_settle_time, seed]
    properties:
      thickness: {$ref: "#/definitions/positive"}
      packing_guess: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.75}
      pour_velocity: {type: number, minimum: 0}
      ke_per_body: {$ref: "#/definitions/positive"}
      check_interval: {$ref: "#/definitions/positive"}
      max_settle_time: {$ref: "#/definitions/positive"}
      seed: {type: integer, minimum: 1}

  spreading:
    type: object
    additionalProperties: false
    required: [gap, start_clearance, travel_beyond_bed]
    properties:
      gap: {$ref: "#/definitions/gap"}
      start_clearance: {type: number, minimum: 0}
      travel_beyond_bed: {type: number, minimum: 0}

  blade:
    type: object
    additionalProperties: false
    required: [top, sphere_diameter, sphere_spacing]
    properties:
      top: {$ref: "#/definitions/positive"}
      sphere_diameter: {$ref: "#/definitions/positive"}
      sphere_spacing: {$ref: "#/definitions/positive"}

  roller:
    type: object
    additionalProperties: false
    required: [radius, angular_velocity]
    properties:
      radius: {$ref: "#/definitions/positive"}
      angular_velocity: {type: number}

  sweep:
    description: the rod sweep as a table, one row per blade run
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [n_s, a_s, b_s, velocity]
      properties:
        n_s: {$ref: "#/definitions/positive"}
        a_s: {$ref: "#/definitions/positive"}
        b_s: {$ref: "#/definitions/positive"}
        velocity: {$ref: "#/definitions/positive"}

  analysis:
    type: object
    additionalProperties: false
    required: [box, height_samples]
    properties:
      box:
        type: object
        additionalProperties: false
        required: [y, depth_below_surface]
        properties:
          y: {$ref: "#/definitions/range"}
          depth_below_surface: {type: number, minimum: 0}
      height_samples: {type: integer, minimum: 100}

  run:
    type: object
    additionalProperties: false
    required: [ranks_bed, ranks_spreading, ranks_shear, thermo_interval, checkpoint_steps]
    properties:
      ranks_bed: {type: integer, minimum: 1}
      ranks_spreading: {type: integer, minimum: 1}
      ranks_shear: {type: integer, minimum: 1}
      thermo_interval: {$ref: "#/definitions/positive"}
      checkpoint_steps:
        description: steps between the checkpoints of a spreading or shear run; 0 writes none
        type: integer
        minimum: 0

  grains:
    type: object
    additionalProperties: false
    required: [sizes, cells, smoothing, smoothing_report, mc_seed]
    properties:
      sizes:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9]+$"}
        additionalProperties: {$ref: "#/definitions/positive"}
      cells:
        description: stair-step cells per direction; below 10 a grain is not resolved
        type: integer
        minimum: 10
      smoothing: {$ref: "#/definitions/positive"}
      smoothing_report:
        type: array
        minItems: 1
        items: {type: number, minimum: 1}
      mc_seed: {type: integer, minimum: 0}

  shear:
    type: object
    additionalProperties: false
    required: [lattice, volume_fractions, shear_rates, strain, sample_strain, bond_stiffness,
               initial_velocity, seed]
    properties:
      lattice: {type: integer, minimum: 1}
      volume_fractions: {$ref: "#/definitions/positive_list"}
      shear_rates: {$ref: "#/definitions/positive_list"}
      strain: {$ref: "#/definitions/positive"}
      sample_strain: {$ref: "#/definitions/positive"}
      bond_stiffness:
        description: bonds softer than a contact bend a rod as much as its contacts overlap
        type: number
        minimum: 1
      initial_velocity: {type: number, minimum: 0}
      seed: {type: integer, minimum: 0}

  grain_study:
    type: object
    additionalProperties: false
    required: [domain, bed_thickness, gap, analysis_y, depth_below_surface, blade, velocities,
               seeds]
    properties:
      domain:
        type: object
        additionalProperties: false
        required: [width, bed_length]
        properties:
          width: {type: number, minimum: 4}
          bed_length: {$ref: "#/definitions/positive"}
      bed_thickness: {$ref: "#/definitions/positive"}
      gap: {$ref: "#/definitions/gap"}
      analysis_y: {$ref: "#/definitions/range"}
      depth_below_surface: {type: number, minimum: 0}
      blade:
        type: object
        additionalProperties: false
        required: [n_s, a_s, b_s]
        properties:
          n_s: {$ref: "#/definitions/positive"}
          a_s: {$ref: "#/definitions/positive"}
          b_s: {$ref: "#/definitions/positive"}
      velocities: {$ref: "#/definitions/positive_list"}
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}

  tradeoff:
    type: object
    additionalProperties: false
    required: [seeds, case, reference, cheaper, smoothing]
    properties:
      seeds:
        type: array
        minItems: 1
        items: {type: integer}
      case:
        type: object
        additionalProperties: false
        required: [n_s, a_s, b_s, velocity]
        properties:
          n_s: {$ref: "#/definitions/positive"}
          a_s: {$ref: "#/definitions/positive"}
          b_s: {$ref: "#/definitions/positive"}
          velocity: {$ref: "#/definitions/positive"}
      reference: {type: object}
      cheaper:
        type: object
        additionalProperties: {type: array, minItems: 1}
      smoothing: {$ref: "#/definitions/positive_list"}
