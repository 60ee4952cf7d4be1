"""The simple-shear flow of Section 3.1: a fully periodic box of rods, no
gravity, no walls, compressed to a solid fraction phi and sheared with
Lees-Edwards boundaries (a triclinic box tilting in xy, velocities remapped).

Why the rods are bonded spheres here, not rigid bodies: in this LAMMPS
(2025.7.22) `fix deform ... remap v` shifts the velocity of an *atom* that
crosses the sheared y boundary, but `fix rigid/small` recomputes its atoms'
velocities from the body's, which is never shifted, and gives the atoms of a
body straddling the boundary the velocity of the body's centre, off by
gamma-dot L_y from the flow around them (tests/test_shear.py shows both). So
each rod is its spheres held together by stiff `bpm/rotational` bonds
between neighbours along it (normal, shear, bending and twisting springs),
integrated as free spheres: LAMMPS remaps each one. The rod keeps the geometry and mass of the rigid template; its inertia is
that of its spheres' masses (M / n each); its compliance is the bonds'.
"""

from powderbed.dem.shear.bonds import BondModel, check_shear_rate, shear_timestep
from powderbed.dem.shear.lattice import check_volume_fraction, lattice_assembly
from powderbed.dem.shear.run import ShearSettings, shear_flow

__all__ = [
    "BondModel",
    "ShearSettings",
    "check_shear_rate",
    "check_volume_fraction",
    "lattice_assembly",
    "shear_flow",
    "shear_timestep",
]
