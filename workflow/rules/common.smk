import itertools
from pathlib import Path

import pandas as pd
from snakemake.utils import Paramspace

from powderbed.config import check_config

check_config(config)


def as_float(value):
    """Canonical float, so 1 and 1.0 name the same run directory."""
    return float(value)


ROD_RATIOS = [as_float(a) for a in config["rods"]["aspect_ratios"]]

# every combination of the sweep is one blade run
BLADE_RUNS = Paramspace(
    pd.DataFrame(
        list(
            itertools.product(
                *(
                    map(as_float, config["sweep"][k])
                    for k in ("n_s", "a_s", "b_s", "velocity")
                )
            )
        ),
        columns=["n_s", "a_s", "b_s", "velocity"],
    ),
)


wildcard_constraints:
    ar=r"\d+\.\d+",
    mix=r"[a-z]+",
    n_s=r"[0-9.eE+-]+",
    a_s=r"[0-9.eE+-]+",
    b_s=r"[0-9.eE+-]+",
    velocity=r"[0-9.eE+-]+",
    grain=r"[A-Za-z0-9]+",


def rod_template_files(wildcards=None):
    return expand("results/templates/rod_Ar{ar}.mol", ar=ROD_RATIOS)
