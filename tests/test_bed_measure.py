"""The bed measurement on dumps a user brings (built here, not from a run):
bodies across the periodic boundary, floors that are not at z = 0, packings
without contacts, cells in scaled units with a free surface, and the dump
flavours LAMMPS writes."""

import gzip
import json

import numpy as np
import pandas as pd
import pytest

from powderbed.analysis.bed import analyse_bed, body_volumes
from powderbed.analysis.bodies import resting_bodies, union_volume
from powderbed.analysis.voronoi import GHOST_RADII, laguerre_volumes
from powderbed.dem.dump import read_dump
from powderbed.grains.rods import rod_mass_properties
from tests.conftest import RHO, D

WIDTH = 6 * D


def _dump(path, columns: list[str], rows: np.ndarray, box=None, bounds="pp ff ff", steps=(0,)):
    box = box if box is not None else np.array([[0, WIDTH], [0, 10 * D], [0, 10 * D]])
    lines = []
    for step in steps:
        lines += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(rows))]
        lines += [f"ITEM: BOX BOUNDS {bounds}", *(f"{lo:.12g} {hi:.12g}" for lo, hi in box)]
        lines.append("ITEM: ATOMS " + " ".join(columns))
        lines += [" ".join(f"{v:.12g}" for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def _rod(x0: float, y: float, z: float) -> np.ndarray:
    """A 3-sphere rod (A_r = 2, overlap D/2) along x from x0."""
    return np.array([[x0 + k * D / 2, y, z] for k in range(3)])


def test_a_rod_across_the_periodic_boundary_has_its_true_volume(tmp_path):
    # centres at 5.75, 6.25 -> 0.25 and 6.75 -> 0.75 D: written in two pieces
    xyz = _rod(5.75 * D, 3 * D, D / 2)
    xyz[:, 0] %= WIDTH
    rows = np.column_stack([np.arange(1, 4), np.ones(3), xyz, np.full(3, D / 2)])
    bed = read_dump(_dump(tmp_path / "rod.dump", ["id", "mol", "x", "y", "z", "radius"], rows))
    volume = body_volumes(bed.spheres, WIDTH, None).iloc[0]
    exact = rod_mass_properties(3, D, 0.5, RHO).volume
    assert volume == pytest.approx(exact, rel=1e-12)
    # without the periodic image the two pieces would be counted apart
    assert body_volumes(bed.spheres, None, None).iloc[0] > 1.1 * exact


def _chain_union(t: np.ndarray, r: np.ndarray) -> float:
    """Exact union of spheres with centres at `t` on a line: each sphere's
    power cell is a slab, and its ball's part in that slab a solid of
    revolution."""
    volume = 0.0
    for i in range(len(t)):
        lo, hi = -r[i], r[i]
        for j in np.flatnonzero(np.arange(len(t)) != i):
            d = t[j] - t[i]
            plane = (d**2 + r[i] ** 2 - r[j] ** 2) / (2 * d)  # from centre i
            lo, hi = (lo, min(hi, plane)) if d > 0 else (max(lo, plane), hi)
        if hi > lo:
            volume += np.pi * (r[i] ** 2 * (hi - lo) - (hi**3 - lo**3) / 3)
    return volume


def test_the_union_of_spheres_on_a_line_is_exact_to_1e_4():
    """Chains of 3-11 spheres of radii 0.5-1.5 within 4 length units, along a
    random direction: every one has spheres overlapping in threes."""
    rng = np.random.default_rng(7)
    errors = []
    for _ in range(60):
        n = rng.integers(3, 12)
        t, r = np.sort(rng.uniform(0, 4, n)), rng.uniform(0.5, 1.5, n)
        axis = rng.normal(size=3)
        centres = t[:, None] * axis / np.linalg.norm(axis) + rng.normal(size=3)
        exact = _chain_union(t * D, r * D)
        errors.append(union_volume(centres * D, r * D) / exact - 1)
    assert np.max(np.abs(errors)) < 1e-4
    # the sections are not exact: the test measures an error, not a rounding
    assert np.max(np.abs(errors)) > 1e-9


def _clump(seed: int, n: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """A grain-like clump: spheres of radii 0.2-0.5 D, each overlapping the last."""
    rng = np.random.default_rng(seed)
    centres, radii = [np.zeros(3)], [0.5 * D]
    while len(radii) < n:
        r = rng.uniform(0.2, 0.5) * D
        step = rng.normal(size=3)
        centres.append(centres[-1] + step / np.linalg.norm(step) * 0.6 * (r + radii[-1]))
        radii.append(r)
    return np.array(centres), np.array(radii)


def test_the_union_of_a_clump_does_not_depend_on_its_orientation():
    centres, radii = _clump(3)
    volumes = []
    for seed in range(5):
        turn, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
        volumes.append(union_volume(centres @ turn.T, radii))
    assert np.ptp(volumes) / np.mean(volumes) < 1e-4
    assert np.mean(volumes) < 0.8 * np.sum(4 / 3 * np.pi * radii**3)  # they do overlap


def test_a_sphere_inside_the_union_of_others_adds_nothing():
    centres, radii = _clump(5, n=8)
    alone = union_volume(centres, radii)
    # inside one sphere, and inside the union of three (in none of them alone)
    inside_one = centres[2] + 0.1 * radii[2]
    triangle = np.array([[0, 0, 0], [0.7, 0, 0], [0.35, 0.6, 0]]) * D + 5 * D
    three = union_volume(triangle, np.full(3, 0.5 * D))
    small = triangle.mean(axis=0)  # 0.40 D from each centre
    assert union_volume([*centres, inside_one], [*radii, 0.3 * radii[2]]) == pytest.approx(
        alone, rel=1e-12
    )
    joined = union_volume([*triangle, small], [0.5 * D] * 3 + [0.15 * D])
    assert joined == pytest.approx(three, rel=1e-4)


def _stack(z0: float, n: int) -> pd.DataFrame:
    """`n` spheres in a column from z0 up, touching."""
    z = z0 + D / 2 + D * np.arange(n)
    return pd.DataFrame(
        {"body": np.arange(1, n + 1), "x": D, "y": D, "z": z, "radius": np.full(n, D / 2)}
    )


def test_a_bed_on_a_floor_at_five_diameters_rests_on_it():
    column = _stack(5 * D, 4)
    assert len(resting_bodies(column, WIDTH, 0.1 * D / 2, floor=5 * D)) == 4
    # measured from z = 0 every body would be airborne
    assert len(resting_bodies(column, WIDTH, 0.1 * D / 2, floor=0.0)) == 0


def _contact_free(tmp_path, floor: float):
    """Spheres far apart (random sequential addition), one of them on the floor."""
    rng = np.random.default_rng(4)
    xyz = [[D, D, floor + D / 2]]
    while len(xyz) < 30:
        p = rng.uniform([0, 0, floor + 2 * D], [WIDTH, 10 * D, floor + 9 * D])
        if min(np.linalg.norm(p - q) for q in xyz) > 1.5 * D:
            xyz.append(p)
    xyz = np.array(xyz)
    rows = np.column_stack([np.arange(1, 31), xyz, np.full(30, D / 2)])
    box = np.array([[0, WIDTH], [0, 10 * D], [floor, floor + 10 * D]])
    return read_dump(_dump(tmp_path / "rsa.dump", ["id", "x", "y", "z", "radius"], rows, box))


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_a_packing_without_contacts_is_said_and_measured_whole_on_request(tmp_path):
    bed = _contact_free(tmp_path, floor=5 * D)
    box = (np.array([[0, WIDTH], [0, 10 * D]]), (5 * D, 15 * D))
    alone = analyse_bed(bed, *box, n_samples=500)
    assert alone["floor_height"] == pytest.approx(5 * D) and alone["n_airborne"] == 29
    assert "29 of 30 bodies are airborne" in alone["warnings"][0]
    whole = analyse_bed(bed, *box, n_samples=500, all_bodies=True)
    assert whole["n_airborne"] == 0 and whole["n_bodies"] == 30 and not whole["warnings"]
    with pytest.raises(ValueError, match="no body rests on the floor at z = 0"):
        analyse_bed(bed, *box, n_samples=500, floor=0.0)


def _free_surface_bed(diameter: float):
    """100 spheres in the bottom third of a box periodic in x and y, free space above."""
    rng = np.random.default_rng(1)
    size = np.array([6.0, 6.0, 12.0])
    pts = []
    while len(pts) < 100:
        p = rng.uniform([0, 0, 0.5], [6.0, 6.0, 4.0])
        d = p - np.array(pts).reshape(-1, 3)
        d[:, :2] -= size[:2] * np.round(d[:, :2] / size[:2])
        if not len(pts) or np.linalg.norm(d, axis=1).min() > 0.9:
            pts.append(p)
    radii = 0.5 * rng.uniform(0.8, 1.0, len(pts))
    box = np.column_stack([np.zeros(3), size])
    return np.array(pts) * diameter, radii * diameter, box * diameter


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_cells_of_a_bed_with_a_free_surface_sum_to_the_box():
    xyz, r, box = _free_surface_bed(D)
    volume = np.prod(box[:, 1] - box[:, 0])
    cells = laguerre_volumes(xyz, r, box, (True, True, False), GHOST_RADII * r.max())
    assert cells.sum() / volume - 1 == pytest.approx(0.0, abs=1e-12)
    # the former cutoff misses part of the space above the surface
    short = laguerre_volumes(xyz, r, box, (True, True, False), 6.0 * r.max())
    assert abs(short.sum() / volume - 1) > 1e-5


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_cells_in_metres_are_the_cells_in_diameters():
    """voro++ in SI units loses digits; the cells are computed scaled."""
    cells = {}
    for d in (D, 1.0):
        xyz, r, box = _free_surface_bed(d)
        cells[d] = laguerre_volumes(xyz, r, box, (True, True, False), GHOST_RADII * r.max()) / d**3
    assert cells[D] == pytest.approx(cells[1.0], rel=1e-12)


ROWS = np.array([[1, 1, 1.0 * D, 2 * D, D / 2, D / 2], [2, 1, 1.5 * D, 2 * D, D / 2, D / 2]])


def test_every_dump_flavour_reads_as_the_plain_one(tmp_path):
    plain = read_dump(_dump(tmp_path / "plain.dump", ["id", "mol", "x", "y", "z", "radius"], ROWS))
    diameter = ROWS.copy()
    diameter[:, 5] *= 2
    unwrapped = ROWS.copy()
    unwrapped[:, 2] += 2 * WIDTH  # two periods on
    scaled = ROWS.copy()
    scaled[:, 2:5] /= [WIDTH, 10 * D, 10 * D]
    flavours = {
        "diameter": (["id", "mol", "x", "y", "z", "diameter"], diameter),
        "unwrapped": (["id", "mol", "xu", "yu", "zu", "radius"], unwrapped),
        "scaled": (["id", "mol", "xs", "ys", "zs", "radius"], scaled),
        "reordered": (["radius", "z", "y", "x", "mol", "id"], ROWS[:, ::-1]),
    }
    for name, (columns, rows) in flavours.items():
        bed = read_dump(_dump(tmp_path / f"{name}.dump", columns, rows))
        pd.testing.assert_frame_equal(bed.spheres, plain.spheres, rtol=1e-12, obj=name)
    text = (tmp_path / "plain.dump").read_bytes()
    (tmp_path / "plain.dump.gz").write_bytes(gzip.compress(text))
    (tmp_path / "no_suffix").write_bytes(gzip.compress(text))
    for gz in ("plain.dump.gz", "no_suffix"):
        pd.testing.assert_frame_equal(read_dump(tmp_path / gz).spheres, plain.spheres)


def test_a_snapshot_is_picked_by_its_step(tmp_path):
    path = _dump(
        tmp_path / "steps.dump",
        ["id", "x", "y", "z", "radius"],
        ROWS[:, [0, 2, 3, 4, 5]],
        steps=(0, 500, 1000),
    )
    assert read_dump(path).step == 1000
    assert read_dump(path, step=500).step == 500
    with pytest.raises(
        ValueError, match=r"no snapshot of timestep 7 \(it holds \[0, 500, 1000\]\)"
    ):
        read_dump(path, step=7)


@pytest.mark.parametrize(
    "columns, content, match",
    [
        (["id", "x", "y", "z"], None, "lacks the column.*radius \\(or diameter\\)"),
        (["id", "q1", "q2", "q3", "radius"], None, "lacks the column.*x y z \\(or xu yu zu"),
        (None, gzip.compress(b"ITEM: TIMESTEP\n0\n", mtime=0)[:-6], "damaged or truncated gzip"),
        (None, b"\x00\xff\xfe binary", "not a LAMMPS text dump \\(binary content"),
    ],
)
def test_a_dump_that_cannot_be_read_is_refused_naming_why(tmp_path, columns, content, match):
    path = tmp_path / "bad.dump"
    if columns:
        _dump(path, columns, np.ones((2, len(columns))))
    else:
        path.write_bytes(content)
    with pytest.raises(ValueError, match=match):
        read_dump(path)


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_templates_give_each_body_its_type_s_volume(tmp_path, capsys):
    """Rods of two types on a grid: a rod's template volume is the exact
    union of its spheres, so the command gives the same phi_s with its
    templates as without, and says which volume it used; swapped templates
    would not."""
    from powderbed.cli import main
    from powderbed.grains.rods import write_rod_molecules

    long, short = write_rod_molecules(tmp_path, [2.0, 1.5], D, 0.5, RHO)
    rows, body = [], 0
    for i in range(3):
        for j in range(5):
            for k in range(3):
                body += 1
                kind = 1 if body % 3 else 2  # twice as many long rods
                n = 3 if kind == 1 else 2
                for c in _rod(i * 2 * D + D / 2, j * 2 * D + D, k * D + D / 2)[:n]:
                    rows.append([len(rows) + 1, body, kind, *c, D / 2])
    box = np.array([[0, WIDTH], [0, 10 * D], [0, 3 * D]])
    columns = ["id", "mol", "type", "x", "y", "z", "radius"]
    dump = _dump(tmp_path / "rods.dump", columns, np.array(rows), box=box)
    base = [str(dump), "--box", "0", str(WIDTH), str(2 * D), str(8 * D), "0", str(2 * D)]

    def measure(*extra):
        assert main(["analyse-bed", *base, *extra]) == 0
        return json.loads(capsys.readouterr().out)

    union = measure()
    templated = measure("--templates", str(long), str(short))
    swapped = measure("--templates", str(short), str(long))
    assert union["body_volumes"] == "sphere union" and templated["body_volumes"] == "templates"
    assert templated["phi_s"] == pytest.approx(union["phi_s"], rel=1e-9)
    assert abs(swapped["phi_s"] - union["phi_s"]) > 0.01


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_a_template_smaller_than_its_spheres_union_is_reported_beside_it(tmp_path):
    """Clumps whose template volume is 3/4 of their spheres' union, as the
    MSA's stair-step volume is: phi_s divides by the template's, and the
    union's phi_s, the union volume and a warning naming the type stand
    beside it; a template equal to its union (type 2) gives no warning."""
    centres, radii = _clump(11, n=10)
    centres -= centres.mean(axis=0)
    reach = np.linalg.norm(centres, axis=1).max() + radii.max()
    union = union_volume(centres, radii)
    rows, body = [], 0
    for i in range(3):
        for j in range(4):
            body += 1
            kind = 1 if body % 4 else 2
            offset = np.array([(i + 0.5) * 2 * reach, (j + 0.5) * 2 * reach, reach])
            for c, r in zip(centres + offset, radii):
                rows.append([len(rows) + 1, body, kind, *c, r])
    box = np.array([[0, 6 * reach], [0, 8 * reach], [0, 2 * reach]])
    columns = ["id", "mol", "type", "x", "y", "z", "radius"]
    bed = read_dump(_dump(tmp_path / "clumps.dump", columns, np.array(rows), box=box))
    measure_box = (box[:2], (0.0, 2 * reach))
    result = analyse_bed(
        bed, *measure_box, all_bodies=True, type_volumes={1: 0.75 * union, 2: union}
    )
    assert result["body_volumes"] == "templates" and result["n_bodies"] == 12
    assert result["type_union_volumes"][1] == pytest.approx(union, rel=1e-9)
    # 9 bodies of 3/4 volume and 3 whole ones
    assert result["phi_s"] / result["phi_s_sphere_union"] == pytest.approx(
        (9 * 0.75 + 3) / 12, rel=1e-9
    )
    (warning,) = result["warnings"]
    assert "atom types 1 (+33.3 %, 9 bodies);" in warning
    exact = analyse_bed(bed, *measure_box, all_bodies=True, type_volumes={1: union, 2: union})
    assert not exact["warnings"]
    assert exact["phi_s"] == pytest.approx(exact["phi_s_sphere_union"], rel=1e-9)


def _layer_with_flight(tmp_path, in_flight: int):
    """A floor layer of spheres up to y = 8 D, `in_flight` spheres above it,
    and past y = 8 D the overflow: 6 spheres on the floor, 3 in flight."""
    grid = [[(i + 0.5) * D, (j + 0.5) * D, D / 2] for i in range(6) for j in range(8)]
    flying = [[(i + 0.5) * D, 3 * D, 5 * D] for i in range(in_flight)]
    overflow = [[(i + 0.5) * D, 9 * D, D / 2] for i in range(6)]
    overflow += [[(i + 0.5) * D, 9.5 * D, 5 * D] for i in range(3)]
    xyz = np.array(grid + flying + overflow)
    rows = np.column_stack([np.arange(1, len(xyz) + 1), xyz, np.full(len(xyz), D / 2)])
    return read_dump(
        _dump(tmp_path / f"flight{in_flight}.dump", ["id", "x", "y", "z", "radius"], rows)
    )


@pytest.mark.slow  # Voronoi cells by LAMMPS
@pytest.mark.parametrize("in_flight, warned", [(2, False), (8, True)])
def test_bodies_in_flight_over_the_layer_are_told_from_the_overflow(tmp_path, in_flight, warned):
    bed = _layer_with_flight(tmp_path, in_flight)
    m = analyse_bed(
        bed,
        np.array([[0, WIDTH], [1 * D, 7 * D]]),
        (0.0, None),
        n_samples=500,
        floor=0.0,
        bed_end=8 * D,
    )
    assert m["n_overflow"] == 9
    assert m["n_airborne_layer"] == in_flight
    assert m["n_airborne"] == in_flight + 3
    said = [w for w in m["warnings"] if "over the layer are in flight" in w]
    assert bool(said) == warned
    if warned:
        assert said[0].startswith(f"{in_flight} of the {48 + in_flight} bodies over the layer")
