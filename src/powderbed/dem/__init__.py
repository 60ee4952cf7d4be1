"""The DEM side: contact model, LAMMPS scenes and running LAMMPS."""
