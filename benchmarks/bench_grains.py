"""Speed and memory of the grain chain (figures recorded in the README).

1. MSA of one grain (resources/sem/grain1.png at 80 µm) on a 50^3 grid at
   S_F = 1, 3, 5: wall time and peak resident memory, each in a fresh process.
2. On a 25^3 grid, the paper's dense-matrix greedy against the lazy one in
   the same run: times, their ratio, and both sphere counts.
3. Stair-step discretisation of a 50^3 grid for a ~10,000-triangle mesh.

Usage: python benchmarks/bench_grains.py
"""

import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = """
import json, resource, sys, time
from powderbed.grains.sem import reconstruct
from powderbed.grains.voxels import discretise
from powderbed.grains.msa import {fn}
mesh = reconstruct(sys.argv[1], 8e-5)
cells = discretise(mesh.vertices, mesh.faces, int(sys.argv[2]))
start = time.perf_counter()
spheres = {fn}(cells, float(sys.argv[3]))
seconds = time.perf_counter() - start
print(json.dumps({{"seconds": seconds, "n_spheres": len(spheres.radii),
    "n_cells": int(cells.inside.sum()),
    "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
"""


def run_child(fn: str, n: int, sf: float) -> dict:
    image = ROOT / "resources/sem/grain1.png"
    out = subprocess.run(
        [sys.executable, "-c", CHILD.format(fn=fn), str(image), str(n), str(sf)],
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def main() -> None:
    print("1. MSA of grain1 on a 50^3 grid (fresh process each; RSS includes the interpreter)")
    for sf in (1.0, 3.0, 5.0):
        r = run_child("greedy_cover", 50, sf)
        print(
            f"   S_F = {sf:g}: {r['n_spheres']} spheres from {r['n_cells']} cells, "
            f"{r['seconds']:.2f} s, peak RSS {r['peak_rss_mb']:.0f} MB"
        )
    print("2. dense-matrix greedy (paper) against lazy greedy, grain1 on a 25^3 grid")
    for sf in (1.0, 3.0, 5.0):
        dense, lazy = run_child("dense_greedy_cover", 25, sf), run_child("greedy_cover", 25, sf)
        print(
            f"   S_F = {sf:g}: dense {dense['seconds']:.3f} s ({dense['n_spheres']} spheres, "
            f"peak {dense['peak_rss_mb']:.0f} MB), lazy {lazy['seconds']:.3f} s "
            f"({lazy['n_spheres']} spheres, peak {lazy['peak_rss_mb']:.0f} MB), "
            f"ratio {dense['seconds'] / lazy['seconds']:.1f}x, "
            f"same count: {dense['n_spheres'] == lazy['n_spheres']}"
        )
    import trimesh

    from powderbed.grains.voxels import discretise

    mesh = trimesh.creation.uv_sphere(radius=1.0, count=[51, 51])
    discretise(mesh.vertices, mesh.faces, 50)  # warm up
    start = time.perf_counter()
    cells = discretise(mesh.vertices, mesh.faces, 50)
    seconds = time.perf_counter() - start
    print(
        f"3. discretisation, {len(mesh.faces)} triangles, 50^3 cells: {seconds:.3f} s "
        f"({int(cells.inside.sum())} inside)"
    )


if __name__ == "__main__":
    main()
