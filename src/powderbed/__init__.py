"""powderbed: DEM design of powder spreaders (Haeri 2017) on LAMMPS."""
