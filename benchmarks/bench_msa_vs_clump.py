"""Benchmark: powderbed's multi-sphere approximation against CLUMP's
Euclidean-distance-transform generator (clump-python, a benchmark-only
dependency: `pip install -e ".[bench]"`), at equal sphere counts.

Shapes built here at unit scale, scaled to grain size (1e-4): an ellipsoid, a
capsule, a non-convex union of two crossed ellipsoids, a torus, a thin bent
rod (a half-ring tube), and two of the project's grains (resources/sem,
reconstructed at their configured sizes). The implicit shapes are meshed by
marching cubes (pyvista, which clump-python brings). powderbed runs at
S_F = 1, 3, 5 on the pipeline's 50 cells a side, with the paper's covering
radii and with fitted ones; CLUMP gets the same sphere count, its best of
OVERLAPS. Each union's excess (outside the shape, covered) and deficit
(inside, not covered), as fractions of the shape's volume, are counted on
the shape's own stair-step cells at REF_CELLS a side (padded to hold every
sphere); their accuracy is the change from REF_CELLS to COARSE_REF printed
per shape. Printed: sphere counts, errors, powderbed fitted / CLUMP, wall
seconds (alone on one core), and the MSA's time on the 50^3 grid at S_F 1.

Usage: python benchmarks/bench_msa_vs_clump.py [--workdir DIR] [--shapes ...]
"""

import argparse
import contextlib
import io
import tempfile
import time
from pathlib import Path

import numpy as np
import pyvista as pv
import trimesh
from CLUMP import GenerateClump_Euclidean_3D

from powderbed.grains.msa import SphereSet, fit_spheres, greedy_cover, union_errors
from powderbed.grains.sem import reconstruct
from powderbed.grains.voxels import discretise
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]
SCALE = 1e-4  # m per unit: grain size
CELLS = 50  # the pipeline's grains.cells
REF_CELLS = 160
COARSE_REF = 120
SMOOTHING = (1.0, 3.0, 5.0)
OVERLAPS = (0.5, 0.7, 0.8, 0.9, 0.95)
CLUMP_DIV = 30  # voxels along CLUMP's shortest bounding-box edge


def implicit(f, lo, hi, n) -> trimesh.Trimesh:
    """The closed surface f = 0 of f sampled on an n^3 grid over [lo, hi]."""
    axes = [np.linspace(lo[k], hi[k], n) for k in range(3)]
    grid = pv.ImageData(
        dimensions=(n, n, n), spacing=[(hi[k] - lo[k]) / (n - 1) for k in range(3)], origin=lo
    )
    x, y, z = np.meshgrid(*axes, indexing="ij")
    grid.point_data["f"] = f(x, y, z).ravel(order="F")
    surface = grid.contour([0.0], scalars="f").triangulate().clean()
    mesh = trimesh.Trimesh(surface.points, surface.faces.reshape(-1, 4)[:, 1:], process=True)
    trimesh.repair.fix_normals(mesh)
    return mesh


def _ellipsoid_field(a, b, c):
    return lambda x, y, z: (x / a) ** 2 + (y / b) ** 2 + (z / c) ** 2 - 1.0


def _bent_rod(x, y, z, ring=1.0, tube=0.15):
    # distance to the half ring y >= 0 of radius `ring`, ends rounded
    theta = np.clip(np.arctan2(y, x), 0.0, np.pi)
    theta = np.where(y < 0, np.where(x > 0, 0.0, np.pi), theta)
    return np.sqrt((x - ring * np.cos(theta)) ** 2 + (y - ring * np.sin(theta)) ** 2 + z**2) - tube


def shapes(config: dict) -> dict:
    ellipsoid = trimesh.creation.icosphere(subdivisions=4)
    ellipsoid.apply_scale([1.0, 0.6, 0.4])
    crossed = implicit(
        lambda x, y, z: np.minimum(
            _ellipsoid_field(1.0, 0.35, 0.35)(x, y, z), _ellipsoid_field(0.35, 1.0, 0.35)(x, y, z)
        ),
        [-1.1] * 3,
        [1.1] * 3,
        96,
    )
    built = {
        "ellipsoid": ellipsoid,
        "capsule": trimesh.creation.capsule(height=2.0, radius=0.5, count=[48, 48]),
        "crossed ellipsoids": crossed,
        "torus": trimesh.creation.torus(major_radius=1.0, minor_radius=0.3),
        "bent rod": implicit(_bent_rod, [-1.3, -0.4, -0.3], [1.3, 1.3, 0.3], 160),
    }
    for mesh in built.values():
        mesh.apply_scale(SCALE)
    for name in list(config["grains"]["sizes"])[:2]:
        built[name] = reconstruct(
            ROOT / "resources/sem" / f"{name}.png", config["grains"]["sizes"][name]
        )
    for mesh in built.values():
        mesh.apply_translation(-(mesh.bounds[0] + mesh.bounds[1]) / 2.0)
    return built


def errors(reference, centres, radii) -> float:
    e = union_errors(reference, SphereSet(centres, radii, np.zeros(len(radii))))
    return e["excess"], e["deficit"]


def clump_spheres(stl: Path, mesh: trimesh.Trimesh, n: int, overlap: float):
    """CLUMP's EDT clump of `n` spheres, its centres in the mesh's frame."""
    with contextlib.redirect_stdout(io.StringIO()):
        _, clump = GenerateClump_Euclidean_3D(str(stl), n, 0, CLUMP_DIV, overlap)
    # CLUMP reports centres from the middle of its padded voxel grid (2 voxels
    # a side); the same voxelisation gives that grid's place
    pitch = float(np.min(mesh.extents)) / CLUMP_DIV
    voxels = trimesh.load_mesh(stl).voxelized(pitch=pitch, method="subdivide").fill()
    half = (np.array(voxels.matrix.shape) + 4) / 2.0
    index = np.asarray(clump.positions, float) / pitch + half - 3.0
    return voxels.translation + index * pitch, np.asarray(clump.radii, float).ravel()


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--shapes", nargs="+", default=None, help="names of the shapes to run")
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-msa-clump-"))
    workdir.mkdir(parents=True, exist_ok=True)
    config = load_config(ROOT / "config/config.yaml")
    print(
        f"excess + deficit (fractions of the shape's volume) on {REF_CELLS}^3 cells; powderbed on "
        f"{CELLS}^3 cells, CLUMP EDT div {CLUMP_DIV}, its best overlap of {OVERLAPS}; 1 core"
    )
    print(
        f"{'shape':20s} {'S_F':>4s} {'N':>4s} {'covering':>9s} {'fitted':>7s} {'CLUMP':>7s} "
        f"{'overlap':>7s} {'fit/CLUMP':>9s} {'pb s':>6s} {'CLUMP s':>7s}"
    )
    for name, mesh in shapes(config).items():
        if args.shapes and name not in args.shapes:
            continue
        stl = workdir / f"{name.replace(' ', '_')}.stl"
        mesh.export(stl)
        reference = discretise(mesh.vertices, mesh.faces, REF_CELLS)
        coarse = discretise(mesh.vertices, mesh.faces, COARSE_REF)
        cells = discretise(mesh.vertices, mesh.faces, CELLS)
        accuracy = 0.0
        for smoothing in SMOOTHING:
            start = time.perf_counter()
            covering = greedy_cover(cells, smoothing)
            fitted = fit_spheres(cells, covering)
            pb_seconds = time.perf_counter() - start
            n = len(covering.radii)
            cover_err = sum(errors(reference, covering.centres, covering.radii))
            fit_err = sum(errors(reference, fitted.centres, fitted.radii))
            accuracy = max(
                accuracy, abs(fit_err - sum(errors(coarse, fitted.centres, fitted.radii)))
            )
            best = None
            start = time.perf_counter()
            for overlap in OVERLAPS:
                centres, radii = clump_spheres(stl, mesh, n, overlap)
                err = sum(errors(reference, centres, radii))
                if best is None or err < best[0]:
                    best = (err, overlap, len(radii))
            clump_seconds = (time.perf_counter() - start) / len(OVERLAPS)
            print(
                f"{name:20s} {smoothing:4.0f} {n:4d} {cover_err:9.3f} {fit_err:7.3f} {best[0]:7.3f} "
                f"{best[1]:7.1f} {fit_err / best[0]:9.2f} {pb_seconds:6.2f} {clump_seconds:7.2f}"
                + ("" if best[2] == n else f"  (CLUMP stopped at {best[2]} spheres)"),
                flush=True,
            )
        print(
            f"{'':20s} grid accuracy of the errors: {accuracy:.4f} ({COARSE_REF}^3 against {REF_CELLS}^3)"
        )


if __name__ == "__main__":
    main()
