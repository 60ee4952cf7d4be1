"""Rule fig05_flow_curves: Fig. 5 from the flow-curve table and phi_c."""

import json
import sys

import pandas as pd

from powderbed.figures.flow_curves import plot_flow_curves

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
phi_c = json.loads(open(sm.input.phi_c).read())
plot_flow_curves(pd.read_parquet(sm.input.curves), phi_c, sm.output[0])
