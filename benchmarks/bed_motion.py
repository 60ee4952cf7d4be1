"""How far a spreading run disturbs its bed: which bodies could be left out
of the integration (docs/performance.md, "Bodies that cannot move").

On replicate beds of the default rod scene (poured here on two ranks, as in
bench_throughput.py), the default n_s = 5 blade run with a dump of every
particle every EVERY steps. Against each body's place in the poured bed it prints:

- at the dumps where the blade's front has crossed a quarter, half and three
  quarters of the bed, the median displacement along y (D) of the bed's bodies
  still ahead of the front, by distance ahead of the front (columns, D) and by
  their height in the poured bed (rows, D): where the bed ahead is at rest,
  the bodies there could be frozen;
- at every dump, the share of particle spheres at rest (speed below REST)
  more than BEHIND behind the blade's lowest point: the layer that could be
  frozen behind it;
- at every tenth dump, how far ahead of the blade's front and how far behind
  its lowest point the bed moves (where the first 3 D slab along y whose
  bodies' median speed is at most REST starts), and the share of all spheres at rest:
  the most the active window (config `active_window`) could freeze, whose
  mean over the run bounds its saving at 1 / (1 - share).

Usage: python benchmarks/bed_motion.py [--workdir DIR] [--beds N] [--length L]
       [--floor smooth|rough]
"""

import argparse
import re
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from bench_throughput import ROOT, SEEDS, TODAY, with_values

from powderbed.beds import pour_scene_bed
from powderbed.config import scene
from powderbed.dem.dump import read_snapshot
from powderbed.dem.spreading import SpreadPlan
from powderbed.dem.summaries import BED_DUMP
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

EVERY = 25_000  # steps between dumps (0.25 D of blade travel at 0.1 m/s)
REST = 1.0e-3  # m/s
BEHIND = 5.0  # D
BLADE_TYPE = 4  # the blade's spheres after the bed's three rod types (the rough base's: 5)


def dumping_deck(deck):
    def with_dumps(plan: SpreadPlan, segment) -> str:
        dump = f"dump motion all custom {EVERY} motion.*.dump id mol type x y z vx vy vz"
        return re.sub(r"^run ", dump + "\nrun ", deck(plan, segment), count=1, flags=re.M)

    return with_dumps


def spread_with_dumps(config: dict, bed: Path, out: Path) -> list[Path]:
    if not (out / "final.dump").exists():
        sections = {k: config[k] for k in ("material", "contact", "blade", "run")}
        sections.update({k: scene(config, "rods")[k] for k in ("domain", "spreading")})
        row = next(r for r in config["sweep"] if r["n_s"] == 5.0)
        deck, SpreadPlan.deck = SpreadPlan.deck, dumping_deck(SpreadPlan.deck)
        try:
            blade_run(with_values(sections, TODAY), row, bed, out, ranks=1)
        finally:
            SpreadPlan.deck = deck
    return sorted(out.glob("motion.*.dump"), key=lambda p: int(p.name.split(".")[1]))


def motion(bed: Path, dumps: list[Path], d: float) -> tuple[dict, list[tuple]]:
    poured = read_snapshot(bed / BED_DUMP)[0].groupby("mol")[["y", "z"]].mean()
    length = poured["y"].max() - poured["y"].min()
    wanted = {q: poured["y"].min() + q * length for q in (0.25, 0.5, 0.75)}
    tables, rest = {}, []
    for path in dumps:
        s = read_snapshot(path)[0]
        blade, particles = s[s["type"] == BLADE_TYPE], s[s["type"] < BLADE_TYPE]
        front, lowest = blade["y"].max(), blade.loc[blade["z"].idxmin(), "y"]
        bodies = particles.groupby("mol")[["y", "vx", "vy", "vz"]].mean()
        spheres = particles.groupby("mol").size()
        start = poured.loc[bodies.index]
        speed = np.linalg.norm(bodies[["vx", "vy", "vz"]].to_numpy(), axis=1)
        resting = (bodies["y"] < lowest - BEHIND * d) & (speed < REST)
        rest.append((front / d, lowest / d, spheres[resting].sum() / spheres.sum()))
        for q, y in list(wanted.items()):
            if front >= y:
                ahead = start["y"] > front
                table = pd.DataFrame(
                    {
                        "ahead": ((start["y"] - front) / d // 3 * 3)[ahead],
                        "height": (start["z"] / d // 2 * 2)[ahead],
                        "dy": ((bodies["y"] - start["y"]) / d)[ahead],
                    }
                )
                tables[(q, front / d)] = table.pivot_table(
                    index="height", columns="ahead", values="dy", aggfunc="median"
                )
                del wanted[q]
    return tables, rest


def reach(dumps: list[Path], d: float) -> list[tuple]:
    """(front, moving ahead of it, moving behind the lowest point, share of
    spheres at rest) at each dump, lengths in D (module docstring)."""
    rows = []
    for path in dumps:
        s = read_snapshot(path)[0]
        blade, particles = s[s["type"] == BLADE_TYPE], s[s["type"] < BLADE_TYPE]
        front, lowest = blade["y"].max(), blade.loc[blade["z"].idxmin(), "y"]
        speed = np.linalg.norm(particles[["vx", "vy", "vz"]].to_numpy(), axis=1)
        bodies = (
            particles.assign(speed=speed)
            .groupby("mol")
            .agg(y=("y", "mean"), speed=("speed", "max"), spheres=("y", "size"))
        )
        slab = (bodies["y"] / d // 3) * 3
        resting = bodies.groupby(slab)["speed"].median() <= REST
        ahead = _first(resting[resting.index >= front / d], front / d)
        behind = _first(resting[resting.index + 3 <= lowest / d][::-1], lowest / d)
        rest = bodies["spheres"][bodies["speed"] < REST].sum() / bodies["spheres"].sum()
        rows.append((front / d, ahead, behind, rest))
    return rows


def _first(resting: pd.Series, edge: float) -> float:
    """How far from `edge` (D) the first resting slab of `resting` (slabs
    in order away from the edge) starts: the moving zone's extent."""
    if not resting.any():
        return float("inf")
    return abs(resting.index[resting.to_numpy()][0] - edge)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workdir", type=Path, default=None, help="reuses the runs it holds")
    parser.add_argument("--beds", type=int, default=len(SEEDS))
    parser.add_argument("--length", type=float, default=None, help="bed length (D); the config's")
    parser.add_argument(
        "--floor", choices=["smooth", "rough"], default=None, help="domain.floor; the config's"
    )
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-motion-"))
    config = load_config(ROOT / "config/config.yaml")
    if args.length:
        config["domain"]["bed_length"] = args.length
    if args.floor:
        config["domain"]["floor"] = args.floor
    d = config["material"]["sphere_diameter"]
    print(f"beds and runs in {workdir}")
    for seed in SEEDS[: args.beds]:
        bed = pour_scene_bed(config, workdir / "beds" / f"bed{seed}", seed, overrides=TODAY)
        dumps = spread_with_dumps(config, bed, workdir / "runs" / f"bed{seed}")
        tables, rest = motion(bed, dumps, d)
        print(f"\nbed {seed}: median y-displacement (D) of the bed ahead of the blade's front")
        for (q, front), table in tables.items():
            print(f"front at {front:.1f} D ({q:.0%} of the bed); rows: height, columns: D ahead")
            print(table.round(2).to_string())
        print(f"bed {seed}: spheres at rest more than {BEHIND:g} D behind the lowest point")
        for front, lowest, share in rest[:: max(1, len(rest) // 10)]:
            print(f"  front {front:5.1f} D, lowest point {lowest:5.1f} D: {share:.2f}")
        print(f"  mean over the run: {np.mean([r[2] for r in rest]):.2f}")
        rows = reach(dumps, d)
        print(f"bed {seed}: where the bed moves (median speed of a 3 D slab above {REST:g} m/s)")
        for front, ahead, behind, share in rows[::10]:
            print(
                f"  front {front:5.1f} D: moving to {ahead:5.1f} D ahead, {behind:5.1f} D behind"
                f" the lowest point; spheres at rest {share:.2f}"
            )
        mean = np.mean([r[3] for r in rows])
        print(f"  at rest on average {mean:.2f}: the window saves at most {1 / (1 - mean):.2f}x")


if __name__ == "__main__":
    main()
