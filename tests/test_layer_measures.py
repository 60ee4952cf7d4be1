"""The layer measures (powderbed.analysis.layer) on beds whose answers are
known: simple cubic lattices of touching spheres of D filling half the gap,
on the wall and on a base layer of the same lattice, and a covering layer
with a strip taken out of it."""

import math

import numpy as np
import pandas as pd
import pytest

import powderbed.analysis.layer as layer
from powderbed.analysis.bed import BED_END_MARGIN, analyse_bed, layer_packing, measure_spread
from powderbed.analysis.layer import BARE_HEIGHT, bare_fraction, deposited_mass
from powderbed.analysis.roughness import sample_grid, surface_heights
from powderbed.dem.dump import Bed
from powderbed.dem.spreading import FINAL_DUMP, RUN_SUMMARY
from powderbed.dem.summaries import RunSummary
from tests.conftest import RHO, D

R = D / 2
WIDTH = 6  # [D], the lattice's periodic width: six spheres across
GAP = 6.0  # [D]: three layers of the lattice fill half of it
SPHERE = 4 / 3 * math.pi * R**3
# the lattice's solid fraction, pi / 6, over twice its height
HALF_GAP = math.pi / 12
# three layers' solid per unit area (m): three spheres over a cell of D x D
SOLID_HEIGHT = 3 * SPHERE / D**2
# the footprint's y bounds lie on the faces between rows of cells, so the
# cells of the bodies over it tile the box over it
FOOTPRINT = np.array([[0, WIDTH], [2, 8]]) * D


def lattice(rows: int, layers: int, base: bool = False, top: float = 20.0) -> Bed:
    """A simple cubic lattice of touching spheres of D, WIDTH across
    (periodic), `rows` along y and `layers` high on the wall, each sphere its
    own body (the dump's id per sphere); with `base`, one more layer beneath
    as the rough base (atom type 3, what a bed of one body type gives it),
    the bed's layers on it. The box is `top` D high."""
    under = 1 if base else 0
    axes = [np.arange(n) + 0.5 for n in (WIDTH, rows, layers + under)]
    xyz = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3) * D
    in_base = xyz[:, 2] < under * D
    spheres = pd.DataFrame(
        {
            "body": -np.arange(1, len(xyz) + 1),
            "x": xyz[:, 0],
            "y": xyz[:, 1],
            "z": xyz[:, 2],
            "radius": R,
            "type": np.where(in_base, 3, 1),
        }
    )
    box = np.array([[0, WIDTH], [0, rows], [0, top]]) * D
    return Bed(spheres, box, (True, False, False), 0)


def outside_the_discs(footprint: np.ndarray, n_samples: int) -> float:
    """The share of the height grid over `footprint` that no sphere of the
    lattice lies over (on it nothing is below them but the wall or the
    base, which are no bodies): its points D/2 or more from every column."""
    xy = sample_grid(tuple(footprint[0]), tuple(footprint[1]), n_samples) / D
    off = xy - (np.floor(xy) + 0.5)
    return float(np.mean((off**2).sum(axis=1) >= 0.25))


def test_half_a_gap_of_lattice_deposits_half_its_packing_and_its_mass():
    bed = lattice(10, 3)
    volumes = pd.Series(SPHERE, bed.spheres["body"].to_numpy())
    packing = layer_packing(bed.spheres, volumes, FOOTPRINT, 3 * D, GAP * D)
    assert packing["n_bodies_layer"] == 6 * 6 * 3
    assert packing["layer_solid_height"] == pytest.approx(SOLID_HEIGHT, rel=1e-12)
    assert packing["phi_layer_gap"] == pytest.approx(HALF_GAP, rel=1e-9)
    assert deposited_mass(packing["layer_solid_height"], RHO) == pytest.approx(
        RHO * 3 * SPHERE / D**2, rel=1e-12
    )
    assert math.isnan(deposited_mass(SOLID_HEIGHT, None))


WIDTH_STRIP = 2  # [D]
FLOOR = 1.0 * D  # the floor's top, as the rough base's


def _covering_layer(strip: tuple[float, float] | None) -> tuple[np.ndarray, float]:
    """Spheres of D on a square lattice D/8 apart (overlapping: the measure is
    geometric), WIDTH_STRIP wide (periodic) and 20 D long, their centres
    0.15 D below the floor's top at D, as bodies sunk into the base's
    hollows; none whose centre lies in `strip` (y, D). Their centres, and
    the spacing."""
    a = D / 8
    x, y = np.meshgrid(np.arange(16) + 0.5, np.arange(160) + 0.5, indexing="ij")
    xy = np.column_stack([x.ravel(), y.ravel()]) * a
    if strip is not None:
        xy = xy[(xy[:, 1] < strip[0] * D) | (xy[:, 1] > strip[1] * D)]
    return np.column_stack([xy, np.full(len(xy), 0.85 * D)]), a


def test_a_strip_taken_out_of_a_covering_layer_is_bare_less_the_discs_reaching_into_it():
    """Each sphere's surface lies more than BARE_HEIGHT above the floor's top
    within c = sqrt(R^2 - (FLOOR + BARE_HEIGHT D - 0.85 D)^2) = 0.3 D of its
    centre, and these discs (c > a / sqrt 2) cover the plane. Without the
    rows in the strip, a column of the height grid at x is bare from
    y_lo + s(x) to y_hi - s(x) (y_lo, y_hi: the rows beside the strip; s(x)
    = sqrt(c^2 - u^2), u <= a/2 the distance along x to the row's nearest
    centre; the row beyond reaches y_lo - a + c, below y_lo + s).
    So the bare share is (W - 2 c) / L (W = y_hi - y_lo, L the footprint's
    length) up to the discs' scallop, at most 2 (c - sqrt(c^2 - a^2/4)) / L,
    and the grid's rows (dy apart) miscount each column's bare run by less
    than one point: dy / L."""
    strip = (6.0, 10.0)
    centres, a = _covering_layer(strip)
    footprint = np.array([[0, WIDTH_STRIP], [2, 18]]) * D
    n_samples = 10000
    xy = sample_grid(tuple(footprint[0]), tuple(footprint[1]), n_samples)
    radii = np.full(len(centres), R)
    bare = bare_fraction(surface_heights(centres, radii, xy, WIDTH_STRIP * D), FLOOR, D)

    c = math.sqrt(R**2 - (FLOOR + BARE_HEIGHT * D - 0.85 * D) ** 2)
    y = centres[:, 1]
    width = y[y > strip[1] * D].min() - y[y < strip[0] * D].max()
    length = footprint[1, 1] - footprint[1, 0]
    dy = length / len(np.unique(xy[:, 1]))
    scallop = 2 * (c - math.sqrt(c**2 - a**2 / 4))
    assert bare == pytest.approx((width - 2 * c) / length, abs=(scallop + dy) / length)
    # counted from the floor's top itself, the discs would reach further
    c_0 = math.sqrt(R**2 - (FLOOR - 0.85 * D) ** 2)
    assert abs(bare - (width - 2 * c_0) / length) > 3 * (scallop + dy) / length

    full, _ = _covering_layer(None)
    heights = surface_heights(full, np.full(len(full), R), xy, WIDTH_STRIP * D)
    assert bare_fraction(heights, FLOOR, D) == 0.0
    beyond = sample_grid((0, WIDTH_STRIP * D), (22 * D, 30 * D), 2000)
    heights = surface_heights(full, np.full(len(full), R), beyond, WIDTH_STRIP * D)
    assert bare_fraction(heights, FLOOR, D) == 1.0


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_the_gap_box_of_a_lattice_filling_half_the_gap_holds_half_its_packing(monkeypatch):
    """Three layers of the lattice in a gap of 6 D on the wall: clipped at
    the gap's top, the top layer's cells reach it, and the bodies' cells
    tile the box, so phi_s_gap is pi/12 over either footprint (unclipped,
    the top layer's cells would reach the box's top at 20 D: 3 pi/6 / 20);
    the interior packing, its box's top below the surface, is pi/6. One
    tessellation serves both footprints."""
    tessellations, tessellate = [], layer.laguerre_volumes

    def counted(*args, **kwargs):
        tessellations.append(args[2][2].tolist())  # the container's z range
        return tessellate(*args, **kwargs)

    monkeypatch.setattr(layer, "laguerre_volumes", counted)
    bed = lattice(10, 3)
    bed_footprint = np.array([[0, WIDTH], [1, 9]]) * D
    m = analyse_bed(
        bed,
        FOOTPRINT,
        (0.0, None),
        depth=0.5 * D,
        n_samples=2000,
        floor=0.0,
        gap=GAP * D,
        density=RHO,
        bed_footprint=bed_footprint,
        diameter=D,
    )
    assert m["phi_s_gap"] == pytest.approx(HALF_GAP, rel=1e-6)
    assert tessellations == [[0.0, GAP * D]]
    assert m["n_bodies_gap"] == 6 * 6 * 3 and m["phi_s_gap_missing"] == ""
    assert m["phi_s_gap_bed"] == pytest.approx(HALF_GAP, rel=1e-6)
    assert m["n_bodies_gap_bed"] == 6 * 8 * 3
    assert m["phi_layer_gap"] == pytest.approx(HALF_GAP, rel=1e-9)
    assert m["phi_layer_gap_bed"] == pytest.approx(HALF_GAP, rel=1e-9)
    assert m["layer_mass"] == pytest.approx(RHO * SOLID_HEIGHT, rel=1e-9)
    # the box 0.5 D below the mean surface (2.2 D) holds the two lower layers
    assert m["n_bodies"] == 6 * 6 * 2
    assert m["phi_s"] == pytest.approx(math.pi / 6, rel=1e-6)
    # between the columns nothing lies above the wall
    assert m["bare_fraction"] == pytest.approx(outside_the_discs(FOOTPRINT, 2000), abs=1e-12)

    # a gap too low to hold a whole body: NaN, and why
    low = analyse_bed(bed, FOOTPRINT, (0.0, None), depth=0.5 * D, floor=0.0, gap=0.4 * D)
    assert math.isnan(low["phi_s_gap"]) and low["n_bodies_gap"] == 0
    assert low["phi_s_gap_missing"].startswith("no body lies wholly inside the gap box")


@pytest.mark.slow  # Voronoi cells by LAMMPS
def test_a_run_records_every_layer_measure(tmp_path):
    """measure_spread on a run folder built by hand: three layers of the
    lattice on a base layer of it (the rough floor, so the gap counts from
    the base's top at D: counted from the wall, the top layer's cells would
    end at 6 D, 3 pi/6 / 5), 12 D long; the layer's mass by the run's
    recorded density; the `_bed` footprint from BED_END_MARGIN to 12 D less
    it."""
    rows = 12
    bed = lattice(rows, 3, base=True)
    s = bed.spheres
    lines = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(s))]
    lines += ["ITEM: BOX BOUNDS pp ff ff", *(f"{lo:.12g} {hi:.12g}" for lo, hi in bed.box)]
    lines.append("ITEM: ATOMS id mol type x y z radius")
    for i, row in enumerate(s.itertuples()):
        lines.append(f"{i + 1} 0 {row.type} {row.x:.12g} {row.y:.12g} {row.z:.12g} {R:.12g}")
    (tmp_path / FINAL_DUMP).write_text("\n".join(lines) + "\n")
    RunSummary(
        wall_seconds=0.0,
        ranks=1,
        steps=0,
        atoms=len(s),
        atom_steps_per_second=0.0,
        spreader={"spreader": "blade"},
        inputs={
            "material.density": RHO,
            "domain.floor": "rough",
            "domain.bed_length": float(rows),
            "spreading.gap": GAP,
            "spreading.travel_beyond_bed": 2.0,
        },
        bed_bodies_poured=int((s["type"] == 1).sum()),
        mean_body_volume=SPHERE,
        type_volumes={1: SPHERE},
        duration=0.0,
        timestep=1e-7,
        resumed_from_step=None,
    ).write(tmp_path / RUN_SUMMARY)
    analysis = {"box": {"y": [3.0, 9.0], "depth_below_surface": 0.25}, "height_samples": 2000}

    m = measure_spread(tmp_path, analysis, D)
    on_bed = np.array([[0, WIDTH], [BED_END_MARGIN, rows - BED_END_MARGIN]]) * D
    footprint = np.array([[0, WIDTH], [3, 9]]) * D
    expected = {
        "phi_s_gap": HALF_GAP,
        "phi_s_gap_bed": HALF_GAP,
        "phi_layer_gap": HALF_GAP,
        "phi_layer_gap_bed": HALF_GAP,
        "layer_solid_height_bed": SOLID_HEIGHT,
        "layer_mass": RHO * SOLID_HEIGHT,
        "layer_mass_bed": RHO * SOLID_HEIGHT,
        "bare_fraction": outside_the_discs(footprint, 2000),
        "bare_fraction_bed": outside_the_discs(on_bed, 2000),
    }
    assert {k: m[k] for k in expected} == pytest.approx(expected, rel=1e-6)
    counts = {"n_bodies_gap": 6 * 6 * 3, "n_bodies_gap_bed": 6 * 8 * 3, "n_bodies_layer_bed": 144}
    assert {k: m[k] for k in counts} == counts
    assert m["phi_s_gap_missing"] == m["phi_s_gap_bed_missing"] == ""
    assert m["floor_height"] == pytest.approx(D)
