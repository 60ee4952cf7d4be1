"""Rule analyse_run: phi_s and epsilon of one spread bed."""

import json
import sys

import numpy as np

from powderbed.analysis.bed import analyse_bed
from powderbed.dem.dump import read_dump
from powderbed.dem.summaries import RunSummary

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
d = sm.params.diameter
box = sm.params.analysis["box"]
run = RunSummary.read(sm.input.summary)
bed = read_dump(sm.input.dump)
metrics = analyse_bed(
    bed,
    footprint=np.array([bed.box[0], np.array(box["y"]) * d]),
    depth=box["depth_below_surface"] * d,
    n_samples=sm.params.analysis["height_samples"],
    # bodies have their templates' volumes; Eq. 11's V_p is the mean over the mix
    type_volumes=run.type_volumes,
    mean_volume=run.mean_body_volume,
    # the scenes' bottom wall
    floor=0.0,
)
for warning in metrics["warnings"]:
    print(f"warning: {warning}", file=sys.stderr)
# one text column in the tables
metrics["warnings"] = "; ".join(metrics["warnings"])
with open(sm.output[0], "w") as f:
    json.dump({**run.to_dict(), **sm.params.labels, **metrics}, f, indent=2)
print(json.dumps(metrics, indent=2), file=sys.stderr)
