"""Rule analyse_run: phi_s and epsilon of one spread bed."""

import json
import sys
from pathlib import Path

from powderbed.analysis.bed import measure_spread
from powderbed.analysis.heap import measure_heap
from powderbed.dem.summaries import RunSummary

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
run = RunSummary.read(sm.input.summary)
folder = Path(sm.input.summary).parent
metrics = measure_spread(folder, sm.params.analysis, sm.params.diameter, sm.input.bed)
# a run with frames: the heap as it reached the box, the bed's slip ahead of the spreader
if "frames" in sm.input.keys():
    metrics |= measure_heap(folder, sm.params.analysis, sm.params.diameter, sm.input.bed)
# a label (the rule's wildcards) must not be overwritten by a measure of the same name
clash = set(sm.params.labels) & set(metrics)
if clash:
    raise ValueError(f"analyse_run: the labels {sorted(clash)} are also measures' names")
for warning in metrics["warnings"]:
    print(f"warning: {warning}", file=sys.stderr)
# one text column in the tables
metrics["warnings"] = "; ".join(metrics["warnings"])
with open(sm.output[0], "w") as f:
    json.dump({**run.to_dict(), **sm.params.labels, **metrics}, f, indent=2)
print(json.dumps(metrics, indent=2), file=sys.stderr)
