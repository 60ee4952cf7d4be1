"""Rule sweep_gallery: the sweep's blades side by side on one bed."""

import json
import sys

from powderbed.figures.snapshot import plot_gallery

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
runs = [(dump, json.loads(open(m).read())) for dump, m in zip(sm.input.dumps, sm.input.metrics)]
plot_gallery(runs, sm.output[0], sm.params.objective)
