"""Rule grain_tables: Table 2 and the MSA sphere counts."""

import json
import sys

import pandas as pd

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
rows = [json.loads(open(p).read()) for p in sm.input.rows]
table2 = pd.DataFrame(rows)
for col in ("com", "inertia", "cell_width"):
    table2[col] = table2[col].map(json.dumps)
first = ["grain", "volume_error_x1e4", "inertia_error_2norm_x1e3", "inertia_error_infnorm_x1e3"]
table2 = table2[first + [c for c in table2.columns if c not in first]]
table2.to_parquet(sm.output.table2, index=False)
table2.to_csv(sm.output.table2_csv, index=False)
counts = pd.DataFrame([s for p in sm.input.msa for s in json.loads(open(p).read())])
counts["inertia"] = counts["inertia"].map(json.dumps)
counts.to_parquet(sm.output.counts, index=False)
counts.to_csv(sm.output.counts_csv, index=False)
print(table2[first], file=sys.stderr)
print(counts.pivot(index="grain", columns="smoothing", values="n_spheres"), file=sys.stderr)
