"""How well the cost model (powderbed.cost.predicted_study_runs) predicts the
scene study's runs: for every blade run on record (docs/scene_study/runs.csv)
the core-seconds it took (wall x ranks) over those the model gives it from a
finished main job's throughputs, and the same for the study's beds whose
bed.json a results folder holds. It runs nothing. The recorded runs ran on
this project's machines, some beside other jobs (docs/results.md says which):
a ratio above 1 is partly that load.

Usage: python benchmarks/study_cost.py THROUGHPUTS_JSON [--record CSV] [--results DIR]
e.g.   python benchmarks/study_cost.py results/tables/throughputs.json
"""

import argparse
import copy
import json
from pathlib import Path

import pandas as pd

from powderbed import catalogue
from powderbed.cost import predicted_study_runs
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("throughputs", type=Path)
    parser.add_argument("--record", type=Path, default=ROOT / "docs/scene_study/runs.csv")
    parser.add_argument(
        "--results", type=Path, default=ROOT / "results", help="the results root the study ran in"
    )
    args = parser.parse_args()
    measured = json.loads(args.throughputs.read_text())
    record = pd.read_csv(args.record)
    # the study as recorded: every length and speed on record
    config = copy.deepcopy(load_config(ROOT / "config/config.yaml"))
    config["scene_study"]["lengths"] = sorted(record["bed_length"].unique())
    config["scene_study"]["velocities"] = sorted(record["velocity"].unique(), reverse=True)
    predicted = predicted_study_runs(config, measured["beds"], measured["rates"])
    predicted["predicted_s"] = predicted["core_hours"] * 3600
    # each run's folder, as the rules and the cost model name it
    folder = [
        catalogue.folder(
            "scene_study_spread",
            mix="rods",
            length=r.bed_length,
            scene=r.scene,
            seed=r.seed,
            n_s=r.n_s,
            a_s=r.a_s,
            b_s=r.b_s,
            velocity=r.velocity,
        )
        for r in record.itertuples()
    ]
    runs = record.assign(folder=folder).merge(predicted, on="folder", suffixes=("", "_predicted"))
    runs["measured_s"] = runs["wall_seconds"] * runs["ranks"]
    runs["ratio"] = runs["measured_s"] / runs["predicted_s"]
    runs["steps_ratio"] = runs["steps"] / runs["steps_predicted"]
    pd.set_option("display.width", 200)
    print(f"blade runs on record: {len(runs)} of {len(record)} matched to a prediction")
    print("measured / predicted core-s by scene and blade (min, median, max over its runs):")
    keys = ["bed_length", "scene", "velocity", "n_s", "a_s"]
    summary = runs.groupby(keys).agg(
        runs=("ratio", "size"),
        predicted_s=("predicted_s", "first"),
        min=("ratio", "min"),
        median=("ratio", "median"),
        max=("ratio", "max"),
        steps_ratio=("steps_ratio", "median"),
    )
    print(summary.round(2).to_string())
    beds = []
    for row in predicted[predicted["kind"] == "bed"].itertuples():
        path = args.results / row.folder / "bed.json"
        if path.exists():
            bed = json.loads(path.read_text())
            cost = bed["wall_seconds"] * bed["ranks"]
            beds.append(
                {
                    "bed": row.run,
                    "ranks": bed["ranks"],
                    "measured_s": cost,
                    "predicted_s": row.predicted_s,
                    "ratio": cost / row.predicted_s,
                }
            )
    if beds:
        print("\nbeds (measured / predicted core-s; the prediction is of one rank's throughput):")
        print(pd.DataFrame(beds).round(2).to_string(index=False))


if __name__ == "__main__":
    main()
