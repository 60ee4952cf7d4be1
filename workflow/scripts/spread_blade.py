"""Rule spread_blade: one blade spreading run on LAMMPS."""

import json
import sys

from powderbed.dem.runs import spread_with_blade

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
row = sm.params.row
info = spread_with_blade(
    restart=sm.input.restart,
    bed_dump=sm.input.bed_dump,
    bed_summary=sm.input.bed,
    material=sm.params.material,
    contact=sm.params.contact,
    domain=sm.params.domain,
    spreading=sm.params.spreading,
    blade=sm.params.blade,
    run={**sm.params.run, "ranks_spreading": sm.resources.tasks, "launcher": sm.resources.mpi},
    n_s=float(row["n_s"]),
    a_s=float(row["a_s"]),
    b_s=float(row["b_s"]),
    velocity=float(row["velocity"]),
    dump=sm.output.dump,
    log=sm.log.lammps,
    summary=sm.output.summary,
)
print(json.dumps(info, indent=2), file=sys.stderr)
