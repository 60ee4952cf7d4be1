"""Speed of the bed measurement (`powderbed analyse-bed`) per 10^4 spheres
(figures recorded in docs/performance.md).

Three beds of about 10^4 spheres, each written as a text dump: single
spheres, rods (A_r = 2, three spheres) and grains (the MSA of
resources/sem/grain1.png at the workflow's 50^3 cells and S_F = 5), bodies on a
jittered lattice in random orientations, not touching (so measured with
--all-bodies; finding the resting bodies is a k-d tree query, a small part).
For each, the command's wall time (a fresh process: LAMMPS's import included) without
templates (each body's volume the union of its spheres) and with them (each
body its template's volume, plus the union reported beside it), and the
in-process seconds of the union volumes alone. Ratios are to the spheres
bed's time in the same run.

Usage: python benchmarks/bench_analyse_bed.py [--repeats N]
"""

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from powderbed.analysis.bed import body_volumes
from powderbed.dem.dump import read_dump
from powderbed.grains.grain import msa_template
from powderbed.grains.molecule import Template, write_molecule
from powderbed.grains.msa import greedy_cover
from powderbed.grains.rods import rod_template
from powderbed.grains.sem import reconstruct
from powderbed.grains.voxels import discretise

ROOT = Path(__file__).resolve().parents[1]
D = 1e-4
DENSITY = 1300.0
SPHERES = 10_000


def grain() -> Template:
    mesh = reconstruct(ROOT / "resources/sem/grain1.png", 0.8 * D)
    cells = discretise(mesh.vertices, mesh.faces, 50)
    return msa_template(cells, greedy_cover(cells, 5.0), DENSITY, "grain1")


def write_bed(path: Path, template: Template, seed: int) -> None:
    """Copies of `template` on a jittered lattice (spacing 2.1 of the body's
    reach: none overlap), 10 bodies across a periodic x."""
    rng = np.random.default_rng(seed)
    n_bodies = SPHERES // len(template.diameters)
    spacing = 2.1 * template.reach
    nx, ny = 10, 10
    nz = -(-n_bodies // (nx * ny))
    rows = []
    for b in range(n_bodies):
        i, j, k = b % nx, (b // nx) % ny, b // (nx * ny)
        turn, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        at = (np.array([i, j, k]) + 0.5 + rng.uniform(-0.05, 0.05, 3)) * spacing
        for c, d in zip((template.centres - template.props.com) @ turn.T + at, template.diameters):
            rows.append(
                f"{len(rows) + 1} {b + 1} 1 {c[0]:.10g} {c[1]:.10g} {c[2]:.10g} {d / 2:.10g}"
            )
    box = [(0, nx * spacing), (0, ny * spacing), (0, (nz + 1) * spacing)]
    head = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(rows))]
    head += ["ITEM: BOX BOUNDS pp ff ff", *(f"{lo:.10g} {hi:.10g}" for lo, hi in box)]
    head.append("ITEM: ATOMS id mol type x y z radius")
    path.write_text("\n".join(head + rows) + "\n")


def command_seconds(*args: str) -> float:
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "powderbed", "analyse-bed", "--all-bodies", *args],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=2)
    repeats = parser.parse_args().repeats
    kinds = {
        "spheres": rod_template(1.0, D, 0.5, DENSITY),
        "rods": rod_template(2.0, D, 0.5, DENSITY),
        "grains": grain(),
    }
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        for name, template in kinds.items():
            write_bed(folder / f"{name}.dump", template, seed=1)
            write_molecule(folder / f"{name}.mol", template)
        print(f"seconds per 10^4 spheres (best of {repeats}; a fresh process each)")
        base = None
        for name, template in kinds.items():
            dump, mol = str(folder / f"{name}.dump"), str(folder / f"{name}.mol")
            bed = read_dump(dump)
            spheres = bed.spheres
            per = 1e4 / len(spheres)
            union = min(command_seconds(dump) for _ in range(repeats)) * per
            templated = min(
                command_seconds(dump, "--templates", mol, "--density", str(DENSITY))
                for _ in range(repeats)
            )
            start = time.perf_counter()
            body_volumes(spheres, float(np.diff(bed.box[0])[0]), None)
            volumes = (time.perf_counter() - start) * per
            base = base or union
            print(
                f"  {name:8s} ({len(spheres)} spheres, {len(template.diameters)} per body): "
                f"analyse-bed {union:.2f} s ({union / base:.2f} x spheres), with --templates "
                f"{templated * per:.2f} s; the union volumes alone {volumes:.2f} s"
            )


if __name__ == "__main__":
    main()
