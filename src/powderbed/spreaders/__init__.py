"""Spreaders: the super-ellipse blade (Eq. 6) and how it becomes LAMMPS atoms."""
