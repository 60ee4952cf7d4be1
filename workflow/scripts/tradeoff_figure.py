"""Rule tradeoff_figure: accuracy against cost, one curve per knob."""

import sys

import pandas as pd

from powderbed.figures.tradeoff import plot_tradeoff

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_tradeoff(pd.read_parquet(sm.input[0]), sm.output[0])
