"""Rule rainfall_bed: pour and settle the bed on LAMMPS."""

import json
import sys

from powderbed.dem.runs import rainfall_bed

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
info = rainfall_bed(
    template_files=list(sm.input.templates),
    fractions=sm.params.fractions,
    material=sm.params.material,
    contact=sm.params.contact,
    domain=sm.params.domain,
    bed=sm.params.bed,
    ranks=sm.resources.tasks,
    launcher=sm.resources.mpi,
    restart=sm.output.restart,
    dump=sm.output.dump,
    summary=sm.output.summary,
    log=sm.log.lammps,
    reference_stls=list(sm.input.stls) or None,
)
print(json.dumps(info, indent=2), file=sys.stderr)
