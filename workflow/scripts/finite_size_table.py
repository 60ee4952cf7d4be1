"""Rule finite_size_table: every blade at every scale over its beds."""

import json
import sys

import pandas as pd

from powderbed.finite_size import finite_size_table

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
runs = pd.DataFrame([json.loads(open(path).read()) for path in sm.input])
for nested in ("box", "type_volumes", "type_union_volumes"):
    runs[nested] = runs[nested].map(json.dumps)
runs.to_parquet(sm.output.runs, index=False)
table = finite_size_table(runs, {"domain": sm.params.domain})
table.to_csv(sm.output.csv, index=False)
print(table.to_string(), file=sys.stderr)
