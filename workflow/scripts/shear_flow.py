"""Rule shear_flow: one Lees-Edwards shear run of the rod mix on LAMMPS."""

import json
import sys

from powderbed.dem.shear import shear_flow
from powderbed.grains.molecule import read_molecule

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
templates = [read_molecule(path, sm.params.density) for path in sm.input]
info = shear_flow(
    templates=templates,
    fractions=sm.params.fractions,
    contact=sm.params.contact,
    shear=sm.params.shear,
    phi=float(sm.wildcards.phi),
    shear_rate=float(sm.wildcards.rate),
    stress_file=sm.output.stress,
    log=sm.log.lammps,
    summary=sm.output.summary,
    ranks=sm.resources.tasks,
    launcher=sm.resources.mpi,
    checkpoint_steps=sm.params.checkpoint_steps,
)
print(json.dumps(info, indent=2), file=sys.stderr)
