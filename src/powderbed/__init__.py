"""powderbed: DEM design of powder spreaders (Haeri 2017) on LAMMPS."""

from powderbed.dem.engine import preload_mpi

preload_mpi()
