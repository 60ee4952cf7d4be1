"""Rule rainfall_bed: pour and settle the bed on LAMMPS."""

import json
import sys
from pathlib import Path

from powderbed.dem.rainfall import pour_bed

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log.rule, "w")
summary = pour_bed(
    {k: sm.params[k] for k in ("material", "contact", "domain", "bed")},
    template_files=list(sm.input.templates),
    fractions=sm.params.fractions,
    out=Path(sm.output.summary).parent,
    reference_stls=list(sm.input.stls) or None,
    ranks=sm.resources.tasks,
    launcher=sm.resources.mpi,
    checkpoint_steps=sm.params.checkpoint_steps,
    code=sm.params.code,
)
print(json.dumps(summary.to_dict(), indent=2), file=sys.stderr)
