"""Rule optimum: the best blade of the rod sweep."""

import json
import sys

import pandas as pd

from powderbed.analysis.sweep import optimum

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
table = pd.read_parquet(sm.input[0])
best = optimum(table[table["mix"] == "rods"], objective=sm.params.objective)
open(sm.output[0], "w").write(json.dumps(best, indent=2))
print(json.dumps(best, indent=2), file=sys.stderr)
