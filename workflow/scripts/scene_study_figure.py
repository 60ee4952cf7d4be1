"""Rule scene_study_figure: the scene study's measures against the bed's length."""

import sys

import pandas as pd

from powderbed.figures.scene_study import plot_scene_study

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_scene_study(pd.read_csv(sm.input[0]), sm.output[0], sm.params.diameter)
