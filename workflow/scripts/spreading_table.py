"""Rule spreading_table: one row per spreading run."""

import json
import sys

import pandas as pd

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
rows = []
for path in sm.input:
    row = json.loads(open(path).read())
    for nested in ("box", "type_volumes", "type_union_volumes"):
        row[nested] = json.dumps(row[nested])
    row["run_dir"] = str(path).rsplit("/", 1)[0]
    rows.append(row)
table = pd.DataFrame(rows).sort_values(["mix", "spreader", "a_s", "b_s", "velocity", "n_s", "seed"])
table.to_parquet(sm.output.parquet, index=False)
table.to_csv(sm.output.csv, index=False)
print(table[["mix", "spreader", "seed", "n_s", "velocity", "phi_s", "epsilon"]], file=sys.stderr)
