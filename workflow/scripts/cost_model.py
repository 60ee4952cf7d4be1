"""Rule cost_model: predicted core-hours of each overlay it is given (the
paper's scale and the Fig. 6 grid: their main jobs; the scene study at its
full extent: its `scene_study` target), run by run, a `config` column naming
the overlay."""

import json
import sys

import pandas as pd

from powderbed.cost import (
    layer_shares,
    predicted_runs,
    predicted_study_runs,
    throughputs,
    window_bound,
)

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
beds = {
    "rods": [json.loads(open(sm.input.rod_bed).read())],
    "grains": [json.loads(open(p).read()) for p in sm.input.grain_beds],
}
spreading = pd.read_parquet(sm.input.spreading)
rates = throughputs(spreading, pd.read_parquet(sm.input.flow_curves), beds)
shares = layer_shares(spreading, beds, sm.config)
parts = []
predict = {"all": predicted_runs, "scene_study": predicted_study_runs}
for name, target in sm.params.configs.items():
    runs = predict[sm.params.targets[name]](target, beds, rates)
    runs["core_hours_window_bound"] = window_bound(runs, shares)
    total = {
        "kind": "total",
        "run": "all",
        "core_hours": runs["core_hours"].sum(),
        "core_hours_window_bound": runs["core_hours_window_bound"].sum(),
    }
    table = pd.concat([runs, pd.DataFrame([total])], ignore_index=True)
    table.insert(0, "config", name)
    parts.append(table)
    print(f"config/{name}.yaml:", file=sys.stderr)
    print(runs.groupby("kind")[["core_hours", "core_hours_window_bound"]].sum(), file=sys.stderr)
pd.concat(parts, ignore_index=True).to_csv(sm.output.table, index=False)
# what another config's jobs need to predict their walltimes (`run.throughputs`)
with open(sm.output.throughputs, "w") as f:
    json.dump({"rates": rates, "beds": beds}, f, indent=2)
print(json.dumps(rates, indent=2), file=sys.stderr)
print(f"layer shares {shares}", file=sys.stderr)
