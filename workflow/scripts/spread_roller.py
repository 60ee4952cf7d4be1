"""Rule spread_roller: one roller spreading run on LAMMPS."""

import json
import sys

from powderbed.dem.runs import spread_with_roller

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
info = spread_with_roller(
    restart=sm.input.restart,
    bed_dump=sm.input.bed_dump,
    bed_summary=sm.input.bed,
    material=sm.params.material,
    contact=sm.params.contact,
    domain=sm.params.domain,
    spreading=sm.params.spreading,
    roller=sm.params.roller,
    run={**sm.params.run, "ranks_spreading": sm.resources.tasks, "launcher": sm.resources.mpi},
    velocity=float(sm.wildcards.velocity),
    dump=sm.output.dump,
    log=sm.log.lammps,
    summary=sm.output.summary,
)
print(json.dumps(info, indent=2), file=sys.stderr)
