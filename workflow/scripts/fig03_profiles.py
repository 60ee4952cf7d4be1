"""Rule fig03_profiles: the sweep's blade profiles (Fig. 3)."""

import sys

import pandas as pd

from powderbed.figures.blade_sweep import plot_profiles

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_profiles(pd.DataFrame(sm.params.shapes), sm.params.gap, sm.output[0])
