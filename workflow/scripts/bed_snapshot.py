"""Rule bed_snapshot: a picture of one poured bed (side and top views)."""

import json
import sys

from powderbed.figures.snapshot import plot_bed

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
summary = json.loads(open(sm.input.summary).read())
plot_bed(sm.input.dump, summary, sm.params.diameter, sm.params.label, sm.output[0])
