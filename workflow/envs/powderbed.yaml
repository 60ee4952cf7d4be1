# The environment every rule runs in, for `snakemake --use-conda` on a cluster.
# On a workstation `make run` builds the same environment as .venv from
# pyproject.toml (the dependencies come from PyPI: lammps[mpi] brings MPICH).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
