"""The finite-size study (`snakemake finite_size`, config `finite_size`):
the straight edge and the study's blades on beds of increasing size, with
replicates, at each of its velocities. It says from which size on the blade
contrasts stop changing, and so what the default scene can resolve."""

import copy

import pandas as pd

from powderbed.analysis.sweep import blade_summary
from powderbed.config import scene, straight_edge
from powderbed.spreaders.runs import SWEEP_COLUMNS


def scaled_scene(config: dict, scale: float, seed: int | None = None) -> dict:
    """The rod scene with its width, bed length and measurement box along y
    times `scale` (the bed's thickness, the gap and the blades stay)."""
    out = copy.deepcopy(scene(config, "rods", seed))
    for key in ("width", "bed_length"):
        out["domain"][key] = config["domain"][key] * scale
    out["analysis"]["box"]["y"] = [y * scale for y in config["analysis"]["box"]["y"]]
    return out


def study_blades(config: dict) -> pd.DataFrame:
    """Every blade run at each scale: the study's blades and the straight
    edge (powderbed.config.straight_edge), each at every velocity of the study."""
    study = config["finite_size"]
    shapes = [*study["blades"], straight_edge(config)]
    rows = [{**shape, "velocity": v} for v in study["velocities"] for shape in shapes]
    return pd.DataFrame(rows, columns=SWEEP_COLUMNS).astype(float)


def finite_size_table(table: pd.DataFrame, config: dict) -> pd.DataFrame:
    """`blade_summary` at each scale (the analysed runs, with `scale`), with
    the bed's length and width in D."""
    parts = []
    for scale, runs in table.groupby("scale"):
        summary = blade_summary(runs, f"the finite-size study at scale {scale:g}")
        summary.insert(0, "scale", scale)
        summary.insert(1, "bed_length", config["domain"]["bed_length"] * scale)
        summary.insert(2, "width", config["domain"]["width"] * scale)
        parts.append(summary)
    return pd.concat(parts, ignore_index=True)
