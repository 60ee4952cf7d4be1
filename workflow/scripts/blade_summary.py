"""Rule blade_summary: each blade of the rod sweep over its replicate beds."""

import sys

import pandas as pd

from powderbed.analysis.sweep import blade_summary

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
table = pd.read_parquet(sm.input[0])
summary = blade_summary(table[table["mix"] == "rods"], objective=sm.params.objective)
summary.to_csv(sm.output[0], index=False)
print(summary.to_string(), file=sys.stderr)
