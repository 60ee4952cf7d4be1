"""Rule spread_blade: one blade spreading run on LAMMPS."""

import json
import sys
from pathlib import Path

from powderbed.spreaders.blade import blade_of
from powderbed.spreaders.runs import SPREADING_SECTIONS, spread_run

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
sections = {k: sm.params[k] for k in (*SPREADING_SECTIONS, "blade")}
summary = spread_run(
    sections,
    blade_of(sections, sm.params.row),
    bed=Path(sm.input.bed).parent,
    out=Path(sm.output.summary).parent,
    ranks=sm.resources.tasks,
    launcher=sm.resources.mpi,
    code=sm.params.code,
)
print(json.dumps(summary.to_dict(), indent=2), file=sys.stderr)
