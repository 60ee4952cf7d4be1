"""Rule cost_model: predicted core-hours of the paper config, run by run."""

import json
import sys

import pandas as pd

from powderbed.cost import predicted_runs, throughputs

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
beds = {
    "rods": [json.loads(open(sm.input.rod_bed).read())],
    "grains": [json.loads(open(p).read()) for p in sm.input.grain_beds],
}
rates = throughputs(
    pd.read_parquet(sm.input.spreading), pd.read_parquet(sm.input.flow_curves), beds
)
runs = predicted_runs(sm.params.target, beds, rates)
total = pd.DataFrame([{"kind": "total", "run": "all", "core_hours": runs["core_hours"].sum()}])
pd.concat([runs, total], ignore_index=True).to_csv(sm.output.table, index=False)
# what another config's jobs need to predict their walltimes (`run.throughputs`)
with open(sm.output.throughputs, "w") as f:
    json.dump({"rates": rates, "beds": beds}, f, indent=2)
print(json.dumps(rates, indent=2), file=sys.stderr)
print(runs.groupby("kind")["core_hours"].agg(["count", "sum"]), file=sys.stderr)
