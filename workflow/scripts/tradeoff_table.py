"""Rule tradeoff_table: every setting's cost and accuracy against the reference."""

import json
import re
import sys

import pandas as pd

from powderbed.tradeoff import msa_rows, tradeoff_table

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
metrics = [json.loads(open(path).read()) for path in sm.input.metrics]
beds = {}
for path in sm.input.beds:
    setting, seed = re.search(r"tradeoff/([^/]+)/seed(\d+)/bed\.json$", path).groups()
    beds[(setting, int(seed))] = json.loads(open(path).read())
table = pd.concat(
    [
        tradeoff_table(metrics, beds, sm.params.tradeoff),
        msa_rows(json.loads(open(sm.input.msa).read())),
    ],
    ignore_index=True,
)
table.to_parquet(sm.output.parquet, index=False)
table.to_csv(sm.output.csv, index=False)
print(table.to_string(), file=sys.stderr)
