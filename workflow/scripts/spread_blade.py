"""Rule spread_blade: one blade spreading run on LAMMPS."""

import json
import sys

from powderbed.dem.runs import spread_with_blade

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
p = sm.params.run_params
info = spread_with_blade(
    restart=sm.input.restart,
    bed_dump=sm.input.bed_dump,
    bed_summary=sm.input.bed,
    material=sm.params.material,
    contact=sm.params.contact,
    domain=sm.params.domain,
    blade=sm.params.blade,
    run={**sm.params.run, "ranks_spreading": sm.threads},
    n_s=float(p["n_s"]),
    a_s=float(p["a_s"]),
    b_s=float(p["b_s"]),
    velocity=float(p["velocity"]),
    dump=sm.output.dump,
    log=sm.log.lammps,
    summary=sm.output.summary,
)
print(json.dumps(info, indent=2), file=sys.stderr)
