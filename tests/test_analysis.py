"""Voronoi solid fraction and roughness (Section 2.2, Eq. 11) on known beds."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from powderbed.analysis.bed import analyse_bed, layer_packing
from powderbed.analysis.bodies import resting_bodies, union_volume
from powderbed.analysis.roughness import roughness, sample_grid, surface_heights
from powderbed.analysis.voronoi import laguerre_volumes
from powderbed.cli import main
from powderbed.dem.dump import read_dump
from tests.conftest import D


def write_dump(path, xyz, radius, mol=None, box=None, bounds="pp ff ff"):
    n = len(xyz)
    box = box if box is not None else np.column_stack([xyz.min(0) - D, xyz.max(0) + D])
    cols = "id mol x y z radius" if mol is not None else "id x y z radius"
    lines = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(n), f"ITEM: BOX BOUNDS {bounds}"]
    lines += [f"{lo:.12g} {hi:.12g}" for lo, hi in box]
    lines.append(f"ITEM: ATOMS {cols}")
    for i in range(n):
        m = f"{mol[i]} " if mol is not None else ""
        lines.append(
            f"{i + 1} {m}{xyz[i, 0]:.12g} {xyz[i, 1]:.12g} {xyz[i, 2]:.12g} {radius[i]:.12g}"
        )
    path.write_text("\n".join(lines) + "\n")


def cubic_lattice(nx, ny, nz, a):
    g = np.stack(np.meshgrid(*[(np.arange(n) + 0.5) * a for n in (nx, ny, nz)], indexing="ij"), -1)
    return g.reshape(-1, 3), np.array([[0, nx * a], [0, ny * a], [0, nz * a]])


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_simple_cubic_lattice_has_pi_over_6(tmp_path):
    xyz, box = cubic_lattice(6, 10, 8, D)
    write_dump(tmp_path / "sc.dump", xyz, np.full(len(xyz), D / 2), box=box)
    bed = read_dump(tmp_path / "sc.dump")
    footprint = np.array([box[0], [2 * D, 8 * D]])
    result = analyse_bed(bed, footprint, (0, 6 * D), n_samples=500, gap=8 * D)
    assert result["phi_s"] == pytest.approx(math.pi / 6, rel=5e-3)
    assert result["n_bodies"] == 6 * 6 * 6
    # the layer measure: every sphere over the footprint, 8 layers of them in a gap of 8 D
    assert result["n_bodies_layer"] == 6 * 6 * 8
    assert result["phi_layer_gap"] == pytest.approx(math.pi / 6, rel=1e-9)
    # the mean surface lies below 8 D (between the top spheres it drops to
    # the floor), so by the mean surface the layer is denser
    assert result["phi_layer_surface"] == pytest.approx(
        result["layer_solid_height"] / result["mean_height"], rel=1e-12
    )
    assert result["phi_layer_surface"] > math.pi / 6


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_a_box_holding_no_whole_body_has_no_solid_fraction(tmp_path):
    xyz, box = cubic_lattice(6, 10, 2, D)
    write_dump(tmp_path / "sc.dump", xyz, np.full(len(xyz), D / 2), box=box)
    result = analyse_bed(
        read_dump(tmp_path / "sc.dump"), np.array([box[0], [2 * D, 8 * D]]), (0, 0.4 * D)
    )
    assert math.isnan(result["phi_s"]) and result["n_bodies"] == 0


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_rod_lattice_counts_each_body_once(tmp_path):
    # dimers of two spheres half a diameter apart, one per 1.5 x 1 x 1 cell
    cells, box = cubic_lattice(4, 8, 6, D)
    cells[:, 0] *= 1.5
    box[0] *= 1.5
    offset = np.array([D / 4, 0, 0])
    xyz = np.vstack([cells - offset, cells + offset])
    mol = np.concatenate([np.arange(len(cells)), np.arange(len(cells))]) + 1
    write_dump(tmp_path / "rods.dump", xyz, np.full(len(xyz), D / 2), mol=mol, box=box)
    result = analyse_bed(
        read_dump(tmp_path / "rods.dump"), np.array([box[0], [2 * D, 6 * D]]), (0, 4 * D)
    )
    v_rod = union_volume(np.array([-offset, offset]), np.full(2, D / 2))
    assert result["phi_s"] == pytest.approx(v_rod / (1.5 * D**3), rel=5e-3)
    # a template's volume (by atom type) takes the place of the spheres' union,
    # and Eq. 11 divides by the given mean volume
    bed = read_dump(tmp_path / "rods.dump")
    footprint = np.array([box[0], [2 * D, 6 * D]])
    given = analyse_bed(
        bed, footprint, (0, 4 * D), type_volumes={1: 0.5 * v_rod}, mean_volume=8.0 * v_rod
    )
    assert given["phi_s"] == pytest.approx(0.5 * result["phi_s"], rel=1e-12)
    assert given["epsilon"] == pytest.approx(result["epsilon"] / 2, rel=1e-12)
    with pytest.raises(ValueError, match="atom types \\[1\\] have no template volume"):
        analyse_bed(bed, footprint, (0, 4 * D), type_volumes={2: v_rod})


@pytest.mark.slow  # Voronoi cells by LAMMPS
@pytest.mark.parametrize("periodic", [(True, True, True), (True, False, False)])
def test_voronoi_cells_fill_the_box(periodic):
    rng = np.random.default_rng(3)
    box = np.array([[0, 8 * D], [0, 10 * D], [0, 6 * D]])
    xyz = rng.uniform(box[:, 0], box[:, 1], size=(300, 3))
    r = rng.uniform(0.2, 0.5, 300) * D
    cells = laguerre_volumes(xyz, r, box, periodic, ghost_cutoff=4 * D)
    assert cells.sum() == pytest.approx(np.prod(box[:, 1] - box[:, 0]), rel=1e-9)
    assert (cells > 0).all()


def test_the_layer_measure_counts_bodies_cut_by_the_footprint_edge_right_on_average():
    """Bodies every 0.37 D along y, the footprint's edges anywhere among them:
    counted whole by their centres, their solid height is right on average
    over the edges' positions (the count errs by at most one body each time)."""
    rng = np.random.default_rng(4)
    spacing, volume, width = 0.37 * D, 0.1 * D**3, 2 * D
    y = np.arange(200) * spacing
    spheres = pd.DataFrame({"body": np.arange(200), "y": y})
    volumes = pd.Series(volume, index=spheres["body"])
    heights = []
    for start in rng.uniform(10 * D, 20 * D, 400):
        footprint = np.array([[0, width], [start, start + 30 * D]])
        layer = layer_packing(spheres, volumes, footprint, surface=D, gap=2 * D)
        assert abs(layer["n_bodies_layer"] - 30 * D / spacing) <= 1
        heights.append(layer["layer_solid_height"])
    exact = volume / (spacing * width)
    assert np.mean(heights) == pytest.approx(exact, rel=2e-3)
    assert layer["phi_layer_gap"] == pytest.approx(layer["layer_solid_height"] / (2 * D))


def test_flat_surface_has_zero_roughness():
    assert roughness(np.full(5000, 3.2 * D), D**3) == 0.0


def test_roughness_of_a_known_height_field():
    h = np.where(np.arange(5000) % 2 == 0, 0.0, 2 * D)  # std = D
    assert roughness(h, 8 * D**3) == pytest.approx(0.5)


def test_heights_of_a_square_monolayer_match_the_analytic_mean():
    # touching spheres on the floor: mean height (5/12) pi r over a cell
    xyz, box = cubic_lattice(10, 10, 1, D)
    points = sample_grid((0, 10 * D), (0, 10 * D), 20000)
    h = surface_heights(xyz, np.full(len(xyz), D / 2), points, period_x=10 * D)
    assert h.max() == pytest.approx(D, rel=1e-3)
    assert h.mean() == pytest.approx(5 / 12 * math.pi * D / 2, rel=5e-3)


def test_union_volume_of_three_overlapping_spheres_matches_monte_carlo():
    # three mutually overlapping spheres are integrated over sections
    c = np.array([[0, 0, 0], [0.6, 0, 0], [0.3, 0.5, 0]]) * D
    r = np.full(3, 0.5 * D)
    sections = union_volume(c, r)
    rng = np.random.default_rng(0)
    p = rng.uniform(c.min(0) - r[0], c.max(0) + r[0], size=(400_000, 3))
    inside = (((p[:, None, :] - c[None]) ** 2).sum(-1) <= r[0] ** 2).any(1)
    mc = inside.mean() * np.prod(c.max(0) - c.min(0) + 2 * r[0])
    assert sections == pytest.approx(mc, rel=5e-3)
    # two spheres: exact lens formula
    two = union_volume(c[:2], r[:2])
    assert two < 2 * 4 / 3 * math.pi * r[0] ** 3


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_analyse_bed_command_prints_json(tmp_path, capsys):
    xyz, box = cubic_lattice(6, 10, 8, D)
    write_dump(tmp_path / "sc.dump", xyz, np.full(len(xyz), D / 2), box=box)
    lo_hi = [str(v) for v in (0, 6 * D, 2 * D, 8 * D, 0, 6 * D)]
    assert (
        main(["analyse-bed", str(tmp_path / "sc.dump"), "--box", *lo_hi, "--gap", str(8 * D)]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert {"phi_s", "epsilon", "n_bodies"} <= out.keys()
    assert out["phi_layer_gap"] == pytest.approx(math.pi / 6)
    # and as `python -m powderbed`, the installed command's twin
    proc = subprocess.run(
        [sys.executable, "-m", "powderbed", "analyse-bed", str(tmp_path / "sc.dump")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(proc.stdout)["n_bodies"] > 0


def test_analyse_bed_refuses_a_dump_without_radius(tmp_path):
    (tmp_path / "bad.dump").write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff ff\n"
        "0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0.5 0.5 0.5\n"
    )
    with pytest.raises(ValueError, match="radius"):
        read_dump(tmp_path / "bad.dump")


def test_bodies_in_flight_are_not_the_bed():
    r = D / 2
    # 1 on the wall, 2 on 1, 3 beside 2 across the periodic boundary at x = 10 D;
    # 4 (two spheres) in the air with 5 touching it
    spheres = pd.DataFrame(
        {
            "body": [1, 2, 3, 4, 4, 5],
            "x": [0.2 * D, 0.2 * D, 9.2 * D, 5 * D, 5 * D, 5 * D],
            "y": [5 * D] * 6,
            "z": [r, 3 * r, 3 * r, 5 * r, 7 * r, 9 * r],
            "radius": [r] * 6,
        }
    )
    assert sorted(resting_bodies(spheres, period_x=10 * D, tolerance=0.05 * D)) == [1, 2, 3]
    assert sorted(resting_bodies(spheres, period_x=None, tolerance=0.05 * D)) == [1, 2]
    # a gap wider than the tolerance parts two bodies
    spheres.loc[1, "z"] = 3 * r + 0.1 * D
    assert sorted(resting_bodies(spheres, period_x=10 * D, tolerance=0.05 * D)) == [1]


def test_python_m_powderbed_is_the_command():
    command = Path(sys.executable).with_name("powderbed")
    for cmd in ([sys.executable, "-m", "powderbed"], [str(command)]):
        proc = subprocess.run([*cmd, "--help"], capture_output=True, text=True, check=True)
        assert proc.stdout.startswith("usage: powderbed")
        assert {"analyse-bed", "voxelize", "msa"} <= set(re.findall(r"[a-z-]+", proc.stdout))


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_a_lattice_on_a_rough_base_has_pi_over_6_down_to_its_bottom_layer(tmp_path):
    """Simple cubic layers over a base layer of the same lattice (atom type
    3): the base bounds the bottom layer's cells, so the box down to the
    base's top holds pi / 6, as a box away from the floor does, and the
    layer's height counts from the base's top. Left out of the tessellation,
    the base would let the bottom layer's cells reach down to the wall: one
    layer of six counted twice as tall.
    """
    xyz, box = cubic_lattice(6, 10, 9, D)
    base = xyz[:, 2] < D
    path = tmp_path / "on_base.dump"
    lines = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(xyz))]
    lines += ["ITEM: BOX BOUNDS pp ff ff", *(f"{lo:.12g} {hi:.12g}" for lo, hi in box)]
    lines.append("ITEM: ATOMS id mol type x y z radius")
    for i, (p, b) in enumerate(zip(xyz, base)):
        mol, kind = (0, 3) if b else (i + 1, 1)
        lines.append(f"{i + 1} {mol} {kind} {p[0]:.12g} {p[1]:.12g} {p[2]:.12g} {D / 2:.12g}")
    path.write_text("\n".join(lines) + "\n")
    bed = read_dump(path)
    footprint = np.array([box[0], [2 * D, 8 * D]])
    on_base = analyse_bed(bed, footprint, (D, 7 * D), n_samples=500, gap=8 * D, base_type=3)
    assert on_base["phi_s"] == pytest.approx(math.pi / 6, rel=5e-3)
    assert on_base["n_bodies"] == 6 * 6 * 6  # the base's spheres are not bodies
    assert on_base["n_bodies_layer"] == 6 * 6 * 8
    assert on_base["floor_height"] == pytest.approx(D)
    assert on_base["phi_layer_surface"] == pytest.approx(
        on_base["layer_solid_height"] / (on_base["mean_height"] - D), rel=1e-12
    )
    spheres = bed.spheres
    without_base = type(bed)(spheres[spheres["type"] != 3], bed.box, bed.periodic, bed.step)
    on_wall = analyse_bed(without_base, footprint, (D, 7 * D), n_samples=500, floor=D)
    assert on_wall["n_bodies"] == on_base["n_bodies"]
    assert on_wall["phi_s"] == pytest.approx(6 / 7 * math.pi / 6, rel=5e-3)


@pytest.mark.parametrize(
    "atoms, options, says",
    [
        (1, [], "has no area (one body"),
        (0, [], "holds no atoms"),
        (8, ["--samples", "0"], "--samples 0: at least 1"),
        (8, ["--samples", "-5"], "--samples -5: at least 1"),
        (8, ["--gap", "-1"], "--gap -1: must be a positive number"),
        (8, ["--floor", "1e9"], "--floor 1e+09 lies above the lowest sphere's centre"),
        (8, ["--depth", "-1"], "--depth -1: must be a number >= 0"),
        (-8, [], "have a radius <= 0"),
    ],
)
def test_analyse_bed_refuses_what_it_cannot_measure_in_one_line(tmp_path, capsys, atoms, options, says):
    """A dump of one atom or none, a sphere of negative radius, and options no
    bed is measured with: exit 2 and one line naming the fault, no traceback
    and no packing fraction."""
    xyz, box = cubic_lattice(2, 2, 2, D)
    radius = np.full(8, D / 2)
    if atoms < 0:
        radius[3] = -D / 2
    write_dump(tmp_path / "bed.dump", xyz[: abs(atoms)], radius[: abs(atoms)], box=box)
    assert main(["analyse-bed", str(tmp_path / "bed.dump"), *options]) == 2
    out, err = capsys.readouterr()
    assert out == "" and says in err and len(err.strip().splitlines()) == 1
