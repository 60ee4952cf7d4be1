"""Rule spreading_table: one row per spreading run."""

import json
import sys

import pandas as pd

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
rows = []
for path in sm.input:
    row = json.loads(open(path).read())
    row["box"] = json.dumps(row["box"])
    row["spreader"] = "blade"
    row["run_dir"] = str(path).rsplit("/", 1)[0]
    rows.append(row)
table = pd.DataFrame(rows).sort_values(["a_s", "b_s", "velocity", "n_s"])
table.to_parquet(sm.output.parquet, index=False)
table.to_csv(sm.output.csv, index=False)
print(table[["n_s", "a_s", "b_s", "velocity", "phi_s", "roughness"]], file=sys.stderr)
