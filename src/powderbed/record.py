"""The scene study's record across machines: every analysed run of
`snakemake scene_study_rods` (its `metrics.json`) as a row of
docs/scene_study/runs.csv, then the study's tables from every row recorded.

The study takes more core-hours than one sitting on one machine has, and a
new machine starts with an empty `results/`. So each sitting records the
runs it finished, a row each, with the date and the commit. A later row of
the same scene, bed and blade replaces the earlier one. The tables are those
`scene_study_table` writes (powderbed.scene_study), over every scene
recorded, against the longest bed in `--reference-scene`, the rule for
the default scene (`scene_decision`), each scene that spreads another's
pours (the dam) against it and each other V against `--velocity`, both
paired by bed (`on_same_pours`, `against_velocity`), and the study's figure (powderbed.figures.scene_study) from them.

With `--mix grains` the same for the grain study's scene study
(`snakemake scene_study_grains`): its runs (results/scene_study/grains) in
docs/scene_study/grain_runs.csv, blade and roller told apart by kind.

Usage: python -m powderbed.record [--mix rods] [--results results/scene_study/MIX]
       [--record docs/scene_study/runs.csv] [--figure docs/scene_study/scene_study.png]
       [--reference-scene smooth] [--velocity 0.1] [--print-only]
"""

import argparse
import json
import subprocess
from datetime import date
from pathlib import Path

import pandas as pd

from powderbed import catalogue
from powderbed.analysis.sweep import MEASURES, by_pour
from powderbed.figures.scene_study import plot_scene_study
from powderbed.scene_study import (
    STUDY_KEYS,
    against_reference,
    against_velocity,
    on_same_pours,
    scene_decision,
    scene_study_table,
)

# a run of the record: its scene and bed (the seed and which pour of it: a seed
# poured on another machine is another bed), its spreader (a roller has no
# n_s, a_s, b_s)
KEY = ["bed_length", "scene", "seed", "bed_digest", "spreader", "n_s", "a_s", "b_s", "velocity"]
# what the tables read of a run, besides its measures: the bodies measured,
# the run's cost, the window's share, the run's own warnings
KEPT = [
    *KEY,
    "bed_scene",
    *MEASURES,
    "n_floor_slip",
    "n_slip_ahead",
    "heap_front_y",
    "heap_spreader_y",
    "n_bodies",
    "n_bodies_layer",
    "wall_seconds",
    "ranks",
    "steps",
    "frozen_fraction",
    "frozen_hits",
    "material.sphere_diameter",
    "warnings",
]


def collect(results: Path) -> pd.DataFrame:
    """Every analysed run under `results`, its KEPT columns (NaN for a
    measure a run has not: heap measures need frames), dated and with the
    commit of the code that measured it."""
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    paths = sorted(results.glob("L*/*/seed*/**/metrics.json"))
    rows = [json.loads(p.read_text()) for p in paths]
    unnamed = [str(p) for p, row in zip(paths, rows) if "scene" not in row]
    if unnamed:
        raise SystemExit(
            f"{unnamed[0]} (and {len(unnamed) - 1} more) names no `scene`: analysed before "
            "the study's scenes were named so (`floor` then); run the study's target again, "
            "which re-analyses them, before recording"
        )
    runs = pd.DataFrame(rows).reindex(columns=KEPT)
    # no warnings is "" in metrics.json and empty (NaN) in the record
    runs["warnings"] = runs["warnings"].replace("", None)
    return runs.assign(recorded=date.today().isoformat(), commit=commit)


def merged(record: Path, new: pd.DataFrame) -> pd.DataFrame:
    """The record with `new`'s rows, each replacing a recorded row of the
    same KEY whose measures differ. A run recorded again unchanged keeps
    its row: its date and commit stay those of the sitting that measured it."""
    if not record.exists():
        return new
    old = pd.read_csv(record, dtype={"commit": str, "recorded": str, "warnings": str})
    # a column added to KEPT since (bed_scene, spreader) is empty in the rows before it
    old = old.reindex(columns=new.columns)
    old["spreader"] = old["spreader"].astype(object).fillna("blade")
    both = pd.concat([old, new], ignore_index=True).drop_duplicates(subset=KEPT, keep="first")
    return both.drop_duplicates(subset=KEY, keep="last").sort_values(KEY, ignore_index=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mix", choices=list(STUDY_KEYS), default="rods")
    parser.add_argument(
        "--results", type=Path, help="default results/scene_study/MIX (the default config's root)"
    )
    parser.add_argument(
        "--record", type=Path, help="default docs/scene_study/runs.csv (grains: grain_runs.csv)"
    )
    parser.add_argument(
        "--figure",
        type=Path,
        help="default docs/scene_study/scene_study.png (grains: grain_scene_study.png)",
    )
    parser.add_argument("--reference-scene", default="smooth")
    parser.add_argument(
        "--velocity", type=float, default=0.1, help="m/s, the V others are compared with"
    )
    parser.add_argument(
        "--print-only", action="store_true", help="write neither the record nor the figure"
    )
    args = parser.parse_args()
    grains = args.mix == "grains"
    # the mix's folder of the study's beds (powderbed.catalogue)
    mix_folder = catalogue.STUDY_BED.split("/L{length}")[0].format(mix=args.mix)
    args.results = args.results or Path("results") / mix_folder
    args.record = args.record or Path("docs/scene_study") / (
        "grain_runs.csv" if grains else "runs.csv"
    )
    name = "grain_scene_study.png" if grains else "scene_study.png"
    args.figure = args.figure or Path("docs/scene_study") / name
    keys = STUDY_KEYS[args.mix]
    runs = merged(args.record, collect(args.results))
    if not args.print_only:
        args.record.parent.mkdir(parents=True, exist_ok=True)
        runs.to_csv(args.record, index=False)
        print(f"{args.record}: {len(runs)} runs")
    d = runs["material.sphere_diameter"]
    lengths = ("floor_slip", "slip_ahead", "heap_height", "layer_solid_height")
    # the tables pair runs by the pour they spread
    in_d = by_pour(runs.assign(**{k: runs[k] / d for k in lengths}))
    shown = ["bed_length", "scene", *keys[:-1], "beds", "phi_s_mean", "phi_s_ci95"]
    shown += [f"{m}_mean" for m in ("epsilon", "layer_solid_height", "n_overflow")]
    shown += [f"{m}_mean" for m in ("floor_slip", "slip_ahead", "heap_height")]
    table = scene_study_table(in_d, keys)
    if not args.print_only:
        plot_scene_study(table, args.figure, diameter=1.0)
        print(f"{args.figure}: the figure")
    print("per scene and blade (lengths in D):")
    print(table.reindex(columns=[*shown, "core_seconds_mean"]).to_string(index=False))
    reference = (float(runs["bed_length"].max()), args.reference_scene)
    print(f"against the {reference[0]:g} D bed in the {reference[1]} scene:")
    print(against_reference(in_d, reference, keys).to_string(index=False))
    print("the default scene's rule (each scene against its own longest bed):")
    print(scene_decision(by_pour(runs), keys).to_string(index=False))
    print("scenes on another scene's pours against it, paired by bed (lengths in D):")
    print(on_same_pours(in_d, keys).to_string(index=False))
    print(f"other V against {args.velocity:g} m/s on the same beds, paired (lengths in D):")
    print(against_velocity(in_d, args.velocity, keys).to_string(index=False))


if __name__ == "__main__":
    main()
