"""Rule scene_study_table: every spreader of a mix's study on every scene over its beds, each scene against the reference, the default scene's rule, the scenes on another's pours and the other V against them."""

import json
import sys

import pandas as pd

from powderbed.scene_study import (
    against_reference,
    against_velocity,
    on_same_pours,
    scene_decision,
    scene_study_table,
)

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
runs = pd.DataFrame([json.loads(open(path).read()) for path in sm.input])
for nested in ("box", "type_volumes", "type_union_volumes"):
    runs[nested] = runs[nested].map(json.dumps)
runs.to_parquet(sm.output.runs, index=False)
keys = list(sm.params.spreader_keys)
table = scene_study_table(runs, keys)
table.to_csv(sm.output.csv, index=False)
print(table.to_string(), file=sys.stderr)
length, scene = sm.params.reference
reference = against_reference(runs, (float(length), scene), keys)
reference.to_csv(sm.output.reference, index=False)
print(reference.to_string(), file=sys.stderr)
decision = scene_decision(runs, keys)
decision.to_csv(sm.output.decision, index=False)
print(decision.to_string(), file=sys.stderr)
same_pours = on_same_pours(runs, keys)
same_pours.to_csv(sm.output.same_pours, index=False)
print(same_pours.to_string(), file=sys.stderr)
speed = against_velocity(runs, sm.params.velocity, keys)
speed.to_csv(sm.output.speed, index=False)
print(speed.to_string(), file=sys.stderr)
