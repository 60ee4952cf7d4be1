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


GRAINS = list(config["grains"]["sizes"])
# inputs users bring live beside the Snakefile, whatever --directory says
RESOURCES = Path(workflow.main_snakefile).parent / "resources"


def grain_image(wildcards):
    for ext in ("png", "tif", "tiff"):
        path = RESOURCES / "sem" / f"{wildcards.grain}.{ext}"
        if path.exists():
            return str(path)
    raise ValueError(
        f"grains.sizes lists {wildcards.grain} but resources/sem/ holds no "
        f"{wildcards.grain}.png, .tif or .tiff (nor resources/stl/ a {wildcards.grain}.stl)"
    )


def grain_stl(wildcards):
    """A user's STL takes the place of the reconstruction."""
    user = RESOURCES / "stl" / f"{wildcards.grain}.stl"
    return str(user) if user.exists() else f"results/grains/{wildcards.grain}/grain.stl"
