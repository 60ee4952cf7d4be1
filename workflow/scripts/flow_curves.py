"""Rule flow_curves: one row per shear-flow run."""

import json
import sys

import pandas as pd

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
rows = [json.loads(open(path).read()) for path in sm.input]
table = pd.DataFrame(rows).sort_values(["phi", "shear_rate"])
table.to_parquet(sm.output.parquet, index=False)
table.to_csv(sm.output.csv, index=False)
print(table[["phi", "shear_rate_star", "pressure_star", "pressure_star_error"]], file=sys.stderr)
