"""What the bed stands on, and what ends it: the rough base (config
`domain.floor`) and the dam across the bed's far end (`spreading.dam_height`)."""

import numpy as np
import pytest
from conftest import ROD_SCENE, ROUGH, TEST_CONFIG, D, base_centres, rod_blade_run

from powderbed.analysis.bed import measure_spread
from powderbed.analysis.heap import measure_heap
from powderbed.dem.base import rough_base
from powderbed.dem.dump import read_dump
from powderbed.dem.summaries import BedSummary

DAM = 3.0  # [D], the most the test scene's 4 D gap allows
# the slip is measured over the test bed's middle
ANALYSIS = {"box": {"y": [3.0, 11.0], "depth_below_surface": 1.0}, "height_samples": 2000}


def _sorted(centres: np.ndarray) -> np.ndarray:
    return centres[np.lexsort((centres[:, 0], centres[:, 1]))]


@pytest.mark.slow
def test_the_bed_lies_on_the_base_which_never_moves(rough_bed):
    """The base's spheres end the pour where they were placed (to the dump's
    ten digits), and the bed's rest on them, not on the wall."""
    summary = BedSummary.read(rough_bed / "bed.json")
    placed = rough_base(ROUGH["width"] * D, ROUGH["bed_length"] * D, D, seed=11)
    assert summary.base_spheres == len(placed)
    poured = base_centres(rough_bed / "bed.dump", summary.base_type)
    np.testing.assert_allclose(poured, _sorted(placed), rtol=1e-9, atol=1e-9 * D)
    spheres = read_dump(rough_bed / "bed.dump").spheres
    bed = spheres[spheres["type"] <= summary.n_types]
    on_wall = (bed["z"] - bed["radius"] < 0.05 * D).sum()
    assert on_wall <= 0.01 * len(bed)


@pytest.mark.slow
def test_a_rough_base_holds_the_bottom_layer_the_smooth_wall_lets_slide(
    rod_bed, rough_bed, tmp_path
):
    """The same pour and blade on both floors: on the smooth wall the heap
    pushes the bottom layer of the box along it by D or more; on the rough
    base it moves less than 0.5 D (issue 28's bound for the default scene).
    Seen on the runs' frames, the smooth wall lets the bottom layer slide
    before the blade reaches it, the base holds it, and the heap runs ahead
    of the blade into the box. The base is still where it was placed when
    the run ends."""
    from powderbed.spreaders.blade import blade_run

    slip, ahead = {}, {}
    for name, bed, domain in (
        ("smooth", rod_bed, ROD_SCENE["domain"]),
        ("rough", rough_bed, ROUGH),
    ):
        run = tmp_path / name
        frames = {**TEST_CONFIG["run"], "snapshots": 12}
        blade_run(**rod_blade_run(bed, run, domain=domain, run=frames))
        measured = measure_spread(run, ANALYSIS, D, bed / "bed.dump")
        assert measured["n_floor_slip"] >= 10
        slip[name] = measured["floor_slip"] / D
        # the lifted box is the box less its bottom layer (on this thin
        # layer it may hold no whole body)
        assert measured["n_bodies_lifted"] <= measured["n_bodies"]
        heap = measure_heap(run, ANALYSIS, D, bed / "bed.dump")
        assert heap["n_slip_ahead"] >= 10
        ahead[name] = heap["slip_ahead"] / D
        box_start = ANALYSIS["box"]["y"][0] * D
        assert heap["heap_front_y"] >= box_start > heap["heap_spreader_y"]
        print(name, slip[name], heap)
    assert slip["smooth"] > 1.0
    assert abs(slip["rough"]) < 0.5
    assert ahead["smooth"] > ahead["rough"] and abs(ahead["rough"]) < 0.5
    summary = BedSummary.read(rough_bed / "bed.json")
    np.testing.assert_array_equal(
        base_centres(tmp_path / "rough" / "final.dump", summary.base_type),
        base_centres(rough_bed / "bed.dump", summary.base_type),
    )
    deck = (tmp_path / "rough" / "in.spread").read_text()
    assert "fix base base freeze" in deck


def _in_the_dam(run, height: float) -> int:
    """Spheres whose centres lie inside the dam's block (one D thick, from
    the floor up to `height`, at the bed's far end) at the run's end."""
    spheres = read_dump(run / "final.dump").spheres
    end = ROD_SCENE["domain"]["bed_length"] * D
    inside = (spheres["y"] > end) & (spheres["y"] < end + D) & (spheres["z"] < height * D)
    return int(inside.sum())


@pytest.mark.slow
def test_a_dam_keeps_every_sphere_out_of_the_bed_s_far_end(rod_bed, tmp_path):
    """Without the dam the heap pushes the bed's bottom past its end; with
    it, nothing gets into the dam."""
    from powderbed.spreaders.blade import blade_run

    for dam in (0.0, DAM):
        spreading = {**ROD_SCENE["spreading"], "dam_height": dam}
        blade_run(**rod_blade_run(rod_bed, tmp_path / f"dam{dam}", spreading=spreading))
    assert _in_the_dam(tmp_path / "dam0.0", DAM) > 0
    assert _in_the_dam(tmp_path / f"dam{DAM}", DAM) == 0
    deck = (tmp_path / f"dam{DAM}" / "in.spread").read_text()
    assert "region dam block" in deck and "wall/gran/region" in deck
