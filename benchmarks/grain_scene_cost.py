"""What the grain study (blade and roller, its seeds, its velocities) would
cost on other scenes: the cost model (powderbed.cost.predicted_runs) from a
finished main job's throughputs, with `grain_study.domain` set to each scene
and the measurement box scaled with the bed's length. It does not run
anything. docs/results.md ("The grain study's scene") records what it gave.

Each scene is WIDTHxLENGTH:FLOOR in D, e.g. 4x8:smooth (today's). With
`--paper-blade` the blade is the paper's optimum as configured (a_s = 100 D,
b_s = 50 D) at every length; without, it is scaled by the bed's length over
the paper's 400 D, as the grain study does (config.grain_study_blade).

Usage: python benchmarks/grain_scene_cost.py THROUGHPUTS_JSON SCENE [SCENE ...]
       [--paper-blade]
e.g.   python benchmarks/grain_scene_cost.py results/tables/throughputs.json \\
         4x8:smooth 6x24:rough 6x48:rough --paper-blade
"""

import argparse
import copy
import json
from pathlib import Path

from powderbed.config import PAPER_BED_LENGTH
from powderbed.cost import predicted_runs
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]
# [D] above the blade's head: its top must clear a head b_s tall over the gap
TOP_CLEARANCE = 5.0


def scene_config(config: dict, width: float, length: float, floor: str, paper_blade: bool) -> dict:
    out = copy.deepcopy(config)
    study = out["grain_study"]
    scale = length / study["domain"]["bed_length"]
    study["analysis_y"] = [y * scale for y in study["analysis_y"]]
    study["domain"].update(width=width, bed_length=length, floor=floor)
    if paper_blade:
        # grain_study_blade scales a_s and b_s by length / 400 D: undo it
        unscale = PAPER_BED_LENGTH / min(length, PAPER_BED_LENGTH)
        study["blade"] = {**study["blade"]}
        study["blade"]["a_s"] *= unscale
        study["blade"]["b_s"] *= unscale
        head = config["grain_study"]["blade"]["b_s"] + study["gap"]
        out["blade"]["top"] = max(out["blade"]["top"], head + TOP_CLEARANCE)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("throughputs", type=Path)
    parser.add_argument("scenes", nargs="+", help="WIDTHxLENGTH:FLOOR, in D")
    parser.add_argument("--paper-blade", action="store_true")
    args = parser.parse_args()
    measured = json.loads(args.throughputs.read_text())
    config = load_config(ROOT / "config/config.yaml")
    print(
        "scene, blade: predicted core-s of the grain study (beds / blade runs / roller runs / all)"
    )
    for text in args.scenes:
        size, _, floor = text.partition(":")
        width, length = (float(x) for x in size.split("x"))
        runs = predicted_runs(
            scene_config(config, width, length, floor, args.paper_blade),
            measured["beds"],
            measured["rates"],
        )
        grains = runs[runs["run"].str.startswith("grains/")]
        kind = grains["run"].str.extract(r"/(blade|roller)/")[0].fillna("bed")
        seconds = grains.groupby(kind)["core_hours"].sum() * 3600
        blade = "the paper's blade" if args.paper_blade else "scaled blade"
        print(
            f"{width:g} D x {length:g} D {floor}, {blade}: "
            f"{seconds.get('bed', 0):,.0f} / {seconds.get('blade', 0):,.0f} / "
            f"{seconds.get('roller', 0):,.0f} / {seconds.sum():,.0f}"
        )


if __name__ == "__main__":
    main()
