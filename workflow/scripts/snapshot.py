"""Rule snapshot: a picture of one spread bed (side and top views)."""

import json
import sys

from powderbed.figures.snapshot import plot_run

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_run(sm.input.dump, json.loads(open(sm.input.metrics).read()), sm.output[0])
