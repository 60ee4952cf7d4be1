# Fidelity levels: the knobs that cost run time, one value each per level.
# A config picks a level with `fidelity: <name>`; a knob written in the
# config's own section wins over its level. Keys are the config's, dotted;
# each knob's covered range (refused outside it) is its `x-covered` in the
# schema, src/powderbed/config.schema.yaml (tabled in config/README.md). The
# `tradeoff` target measures what each knob costs.
quick:
  contact.timestep_fraction: 0.1    # dt / t_c
  domain.width: 4.0                 # [D], L_x, periodic
  domain.bed_length: 16.0           # [D], length of the poured bed along y
  analysis.box.y: [3.0, 13.0]       # [D], the Voronoi measurement box along the bed
  analysis.box.depth_below_surface: 1.0   # [D], its top below the mean surface (its bottom: the wall); bias < 0.005 from 0.75 D on (docs/model.md)
  blade.sphere_diameter: 1.0        # [D], the spheres that make up the blade
  blade.sphere_spacing: 0.75        # [D], their spacing along the profile and across x
  bed.ke_per_body: 1.0e-13          # J, settled once the mean kinetic energy per body is below it
  grains.smoothing: 8.0             # S_F of the grains' molecule files
  shear.lattice: 4                  # rods per side of the shear study's lattice
standard:                           # this config's results in the README
  contact.timestep_fraction: 0.05   # at 0.06 and above a contact's restitution is off by > 0.02 (restitution_timestep.py)
  domain.width: 6.0
  domain.bed_length: 24.0
  analysis.box.y: [5.0, 20.0]
  analysis.box.depth_below_surface: 1.0
  blade.sphere_diameter: 1.0
  blade.sphere_spacing: 0.5
  bed.ke_per_body: 1.0e-14
  grains.smoothing: 5.0
  shear.lattice: 5
paper:                              # Table 1's domain, the paper's S_F and N_p (config/paper.yaml)
  contact.timestep_fraction: 0.05   # the paper does not give its timestep
  domain.width: 24.6
  domain.bed_length: 400.0
  analysis.box.y: [50.0, 350.0]
  analysis.box.depth_below_surface: 1.0
  blade.sphere_diameter: 1.0
  blade.sphere_spacing: 0.5
  bed.ke_per_body: 1.0e-15
  grains.smoothing: 5.0
  shear.lattice: 20
