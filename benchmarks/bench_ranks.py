"""1 against 2 MPI ranks on a bed a cluster user would split: at least
50,000 particle spheres (docs/performance.md, "Two MPI ranks on a large bed").

The default rod bed (poured here on two ranks, as in bench_throughput.py) is
tiled NX x NY times in LAMMPS (`replicate`: x is periodic, so the copies
join seamlessly across it; along y the copies' end slopes meet) into a bed of
its own, its bodies' mass properties copied from the poured bed's. On that
bed the default n_s = 5 blade, as wide as the bed, runs the first STEPS steps
of its spreading run, as `powderbed.dem.spreading` writes it for 1 rank
(`fix rigid`) and for 2 (`fix rigid/small`, the cut balanced on the atoms);
the two alternate, `--repeats` times each, alone on the machine. It prints
LAMMPS's loop time of each, the speed-up of the medians and its range over
the repeats, and LAMMPS's timing breakdown (the share of each part of a
step, averaged over the ranks, and the slowest rank's Modify and Comm).

Usage: python benchmarks/bench_ranks.py [--workdir DIR] [--repeats N] [--steps N]
"""

import argparse
import dataclasses
import re
import tempfile
from pathlib import Path

import numpy as np
from bench_throughput import ROOT, SEEDS, TODAY, with_values

from powderbed.beds import pour_scene_bed
from powderbed.config import scene
from powderbed.dem.checkpoint import Segment
from powderbed.dem.engine import LAMMPS_LOG, run_lammps
from powderbed.dem.scene import fmt, write_data_file
from powderbed.dem.spreading import BedInput, Pass, plan_spread
from powderbed.dem.summaries import BED_DUMP, BED_RESTART, BED_SUMMARY, BedSummary
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_of
from powderbed.spreaders.runs import spreading_scene

NX, NY = 5, 6  # 1709 x 30 = 51,270 particle spheres
STEPS = 3000
PARTS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def replicate_bed(bed: Path, out: Path, density: float) -> Path:
    """The bed in folder `bed` tiled NX x NY times, as a bed folder of its
    own: its atoms (a data file written here, then a restart, at the bed's
    step) and its bodies' rows of the rigid fix's file. (LAMMPS's `replicate`
    refuses the per-atom molecule IDs of `fix property/atom`.) Copy k (x
    fastest) of body m is body m + k M (M bodies), moved by (k mod NX) L_x
    along x and (k div NX) L_y along y; its mass, inertia and velocities are
    the original's."""
    if (out / BED_SUMMARY).exists():
        return out
    out.mkdir(parents=True, exist_ok=True)
    summary = BedSummary.read(bed / BED_SUMMARY)
    atoms, box = _atoms(bed / BED_DUMP)
    rows = {}
    for line in Path(f"{bed / BED_RESTART}.rigid").read_text().splitlines()[3:]:
        values = line.split()
        rows[int(values[0])] = values
    lengths = box[:, 1] - box[:, 0]
    big = box.copy()
    big[:2, 1] = box[:2, 0] + lengths[:2] * [NX, NY]
    width = NX * lengths[0]
    com = np.array([rows[int(m)][2:5] for m in atoms[:, 1]], dtype=float)
    # each atom unwrapped to the image nearest its body's centre of mass
    unwrapped = atoms[:, 2:5].copy()
    unwrapped[:, 0] -= np.round((unwrapped[:, 0] - com[:, 0]) / lengths[0]) * lengths[0]
    lines, bodies, mols = [], [], []
    for k in range(NX * NY):
        shift = np.array([(k % NX) * lengths[0], (k // NX) * lengths[1], 0.0])
        u = unwrapped + shift
        image = np.floor((u[:, 0] - big[0, 0]) / width).astype(int)
        u[:, 0] -= image * width
        for (aid, mol, atom_type, radius), p, n in zip(atoms[:, [0, 1, 5, 6]], u, image):
            new = int(aid) + k * summary.atoms
            lines.append(
                f"{new} {int(atom_type)} {fmt(2 * radius)} {fmt(density)} "
                f"{fmt(p[0])} {fmt(p[1])} {fmt(p[2])} {n} 0 0"
            )
            mols.append(f"{new} {int(mol) + k * summary.n_bodies}")
        for m, values in rows.items():
            c = np.array(values[2:5], dtype=float) + shift
            n = int(np.floor((c[0] - big[0, 0]) / width))
            c[0] -= n * width
            bodies.append(
                " ".join([str(m + k * summary.n_bodies), values[1], *map(fmt, c), *values[5:-3]])
                + f" {n} 0 0"
            )
    # one atom type more than the bed's, for the spreader's spheres (as the pour's)
    n_types = summary.n_types + 1
    write_data_file(
        out / "bed.data", "tiled bed", "sphere", n_types, big, lines, {"Molecules": mols}
    )
    Path(f"{out / BED_RESTART}.rigid").write_text(
        f"# the poured bed's bodies, tiled {NX} x {NY}\n\n{len(bodies)}\n"
        + "\n".join(bodies)
        + "\n"
    )
    deck = out / "in.tile"
    deck.write_text(
        "\n".join(
            [
                "units si",
                "atom_style sphere",
                "atom_modify map array",
                "boundary p m m",
                "newton off",
                "fix mol all property/atom mol ghost yes",
                "read_data bed.data fix mol NULL Molecules",
                f"reset_timestep {summary.restart_step}",
                f"write_restart {BED_RESTART}",
                f"write_dump all custom {BED_DUMP} id mol type x y z radius "
                'modify format float "%.10g"',
            ]
        )
        + "\n"
    )
    run_lammps(deck, out / "log.tile", cwd=out)
    tiles = NX * NY
    dataclasses.replace(
        summary, n_bodies=summary.n_bodies * tiles, atoms=summary.atoms * tiles
    ).write(out / BED_SUMMARY)
    return out


def _atoms(dump: Path) -> tuple[np.ndarray, np.ndarray]:
    """id, mol, x, y, z, type, radius of a poured bed's dump, and its box (3 x 2)."""
    lines = dump.read_text().splitlines()
    box = np.array([lines[5 + k].split()[:2] for k in range(3)], dtype=float)
    at = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS"))
    columns = lines[at].split()[2:]
    data = np.array([ln.split() for ln in lines[at + 1 :]], dtype=float)
    names = ("id", "mol", "x", "y", "z", "type", "radius")
    data = data[:, [columns.index(c) for c in names]]
    assert np.array_equal(np.sort(data[:, 0]), np.arange(1, len(data) + 1)), (
        f"{dump}: atom IDs 1..N"
    )
    return data, box


def first_steps(config: dict, bed: Path, out: Path, ranks: int, steps: int) -> dict:
    """The first `steps` steps of the blade run on `bed`: loop time, breakdown."""
    sections = {k: config[k] for k in ("material", "contact", "blade", "run", "spreading")}
    sections["domain"] = {
        k: v * n for (k, v), n in zip(scene(config, "rods")["domain"].items(), (NX, NY))
    }
    sections = with_values(sections, TODAY)
    row = next(r for r in config["sweep"] if r["n_s"] == 5.0)
    out.mkdir(parents=True, exist_ok=True)
    scene_ = spreading_scene(sections, ranks)
    d = scene_.diameter
    travel = Pass.from_config(sections["spreading"], sections["domain"], d)
    plan = plan_spread(scene_, blade_of(sections, row), BedInput.in_folder(bed), travel, out, False)
    segment = Segment(plan.first, plan.first, plan.first + steps, plan.last, None)
    deck = out / "in.spread"
    deck.write_text(plan.deck(segment))
    run_lammps(deck, out / LAMMPS_LOG, ranks=ranks, cwd=out)
    return breakdown((out / LAMMPS_LOG).read_text())


def breakdown(log: str) -> dict:
    loop = re.findall(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+)", log)
    seconds, procs, steps, atoms = loop[-1]
    table = log[log.rfind("MPI task timing breakdown") :].splitlines()
    parts = {}
    for line in table:
        # Section |  min time  |  avg time  |  max time  |%varavg| %total  ("Other": avg only)
        cells = [c.strip() for c in line.split("|")]
        if cells[0] in PARTS and cells[0] not in parts:
            avg = float(cells[2])
            parts[cells[0]] = {"max": float(cells[3] or avg), "share": float(cells[-1])}
    return {"seconds": float(seconds), "steps": int(steps), "atoms": int(atoms), "parts": parts}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=STEPS)
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-ranks-"))
    config = load_config(ROOT / "config/config.yaml")
    density = config["material"]["density"]
    poured = pour_scene_bed(config, workdir / "beds" / f"bed{SEEDS[0]}", SEEDS[0], overrides=TODAY)
    bed = replicate_bed(poured, workdir / "large_bed", density)
    runs = {1: [], 2: []}
    for repeat in range(args.repeats):
        for ranks in (1, 2):
            result = first_steps(config, bed, workdir / f"ranks{ranks}_{repeat}", ranks, args.steps)
            runs[ranks].append(result)
            print(
                f"{ranks} rank(s), repeat {repeat + 1}: {result['steps']} steps of "
                f"{result['atoms']} atoms in {result['seconds']:.1f} s"
            )
    one, two = ([r["seconds"] for r in runs[k]] for k in (1, 2))
    print(
        f"\nbed of {BedSummary.read(bed / BED_SUMMARY).atoms} particle spheres; median loop time "
        f"1 rank {np.median(one):.1f} s, 2 ranks {np.median(two):.1f} s: speed-up "
        f"{np.median(one) / np.median(two):.2f} ({min(one) / max(two):.2f}-{max(one) / min(two):.2f}"
        " over the repeats)"
    )
    print("timing breakdown, the repeats' mean: % of the loop (avg over ranks); max rank s")
    for ranks in (1, 2):
        mean = {p: np.mean([r["parts"][p]["share"] for r in runs[ranks]]) for p in PARTS}
        worst = {
            p: np.mean([r["parts"][p]["max"] for r in runs[ranks]])
            for p in ("Modify", "Comm", "Pair")
        }
        print(
            f"  {ranks} rank(s): "
            + ", ".join(f"{p} {mean[p]:.1f} %" for p in PARTS)
            + " | slowest rank: "
            + ", ".join(f"{p} {worst[p]:.1f} s" for p in worst)
        )


if __name__ == "__main__":
    main()
