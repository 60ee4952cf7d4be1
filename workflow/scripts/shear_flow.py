"""Rule shear_flow: one Lees-Edwards shear run of the rod mix on LAMMPS."""

import json
import sys
from pathlib import Path

from powderbed.dem.scene import Scene
from powderbed.dem.shear import ShearSettings, shear_flow
from powderbed.grains.molecule import read_molecule

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
p = sm.params
scene = Scene.from_config(
    p.material,
    p.contact,
    ranks=sm.resources.tasks,
    launcher=sm.resources.mpi,
    checkpoint_steps=p.checkpoint_steps,
    code=p.code,
)
summary = shear_flow(
    scene,
    [read_molecule(path, scene.density) for path in sm.input],
    p.fractions,
    ShearSettings.from_config(p.shear),
    phi=float(sm.wildcards.phi),
    shear_rate=float(sm.wildcards.rate),
    out=Path(sm.output.summary).parent,
)
print(json.dumps(summary.to_dict(), indent=2), file=sys.stderr)
