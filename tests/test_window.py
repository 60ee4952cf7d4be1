"""The active window (powderbed.dem.window): the freeze/thaw rule on synthetic
states, and in LAMMPS a frozen body exactly still, thawed before anything
reaches it, and a window that freezes nothing giving the run without it."""

import filecmp
import shutil

import numpy as np
import pandas as pd
import pytest
from conftest import ROUGH, TEST_CONFIG, base_centres, rod_blade_run

from powderbed.dem import spreading
from powderbed.dem.dump import read_snapshot
from powderbed.dem.window import (
    ActiveWindow,
    WindowState,
    Zone,
    choose_frozen,
    count_hits,
    id_ranges,
    near_moving,
    state_dump,
    stilled,
    window_file,
)

D = 1.0e-4
WINDOW = ActiveWindow(
    rest_speed=1e-3, rest_time=1e-3, margin=3 * D, ahead=0.0, interval=5e-4, hit_weights=5.0
)
BOX = np.array([[0.0, 6 * D], [-10 * D, 40 * D], [0.0, 20 * D]])
FAR = Zone(back=1.0, front=1.0)  # a spreader far away


def spheres(ys, xs=None, speed=None) -> pd.DataFrame:
    """One sphere of diameter D per body (molecule k + 1) at y = ys[k] D on the floor."""
    n = len(ys)
    return pd.DataFrame(
        {
            "id": np.arange(1, n + 1),
            "mol": np.arange(1, n + 1),
            "type": 1,
            "x": np.asarray(xs if xs is not None else [0.5] * n) * D,
            "y": np.asarray(ys, dtype=float) * D,
            "z": 0.5 * D,
            "vx": 0.0,
            "vy": np.zeros(n) if speed is None else speed,
            "vz": 0.0,
            "radius": 0.5 * D,
        }
    )


def rested(n: int) -> dict:
    return {b: WINDOW.rest_time for b in range(1, n + 1)}


def test_a_body_at_rest_freezes_only_beyond_the_margin_of_what_moves_and_the_spreader():
    now = spheres([0.05, *range(1, 30)], speed=[0.1] + [0.0] * 29)  # body 1 moves
    zone = Zone(back=20.6 * D, front=21.9 * D)
    frozen, _, moving = choose_frozen(now, now, rested(30), WINDOW.interval, WINDOW, zone, BOX)
    assert list(moving) == [1]
    # body k + 1 at y = k D: its gap to the mover is (k - 1.05) D, frozen beyond
    # 3 D; and none within 3 D of the zone (y + D/2 > 17.6 D, y - D/2 < 24.9 D)
    assert frozen == [k + 1 for k in [*range(5, 18), *range(26, 30)]]


def test_a_body_freezes_only_after_rest_time_and_not_if_it_moved_since_the_last_regroup():
    now = spheres([0, 10, 20])
    before = now.copy()
    before.loc[2, "y"] -= 0.1 * D  # body 3 crept 0.1 D in the interval: 2e-2 m/s on average
    rest = {1: WINDOW.rest_time, 2: WINDOW.rest_time / 2, 3: WINDOW.rest_time}
    frozen, rest_now, _ = choose_frozen(now, before, rest, WINDOW.rest_time / 2, WINDOW, FAR, BOX)
    assert frozen == [1, 2]  # body 2 has now been at rest long enough
    assert rest_now[3] == 0.0
    frozen, rest_now, _ = choose_frozen(
        now, before, {1: 0.0, 2: 0.0, 3: 0.0}, WINDOW.interval, WINDOW, FAR, BOX
    )
    assert frozen == [] and rest_now[1] == WINDOW.interval


def test_the_margin_reaches_across_the_periodic_boundary():
    # 0.4 D apart centre to centre through x = 0, 5.6 D apart inside the box
    now = spheres([0.0, 0.0], xs=[0.2, 5.8], speed=[0.1, 0.0])
    frozen, _, _ = choose_frozen(now, now, rested(2), WINDOW.interval, WINDOW, FAR, BOX)
    assert frozen == []
    frozen, _, _ = choose_frozen(now, now, rested(2), WINDOW.interval, WINDOW, FAR, BOX * [[0, 3]])
    assert frozen == [2]  # in a box 18 D wide they are 5.6 D apart


def test_searching_only_the_candidates_finds_what_the_whole_search_finds():
    rng = np.random.default_rng(7)
    n = 400  # spheres of mixed sizes scattered over the box, a few moving
    now = spheres(rng.uniform(-10, 40, n), xs=rng.uniform(0, 6, n), speed=rng.uniform(0, 0.2, n))
    now["z"] = rng.uniform(0, 20, n) * D
    now["radius"] = rng.uniform(0.3, 0.7, n) * D
    moving = pd.Index(now["mol"][now["vy"] > 0.195])
    candidates = rng.choice(now["mol"], 150, replace=False).tolist()
    whole = near_moving(now, moving, WINDOW.margin, BOX)
    assert 0 < len(whole & set(candidates)) < len(candidates)
    assert near_moving(now, moving, WINDOW.margin, BOX, candidates) == whole & set(candidates)


def test_a_hit_is_a_frozen_body_pressed_by_a_moving_one_or_the_spreader_beyond_its_weights():
    k_n, g = 1500.0, 9.81
    mass = 1e-9
    weight_overlap = mass * g / k_n
    # body 1 frozen; body 2 moving, overlapping it by 6 weights; body 3 at rest,
    # overlapping it by 50 weights; a spreader sphere (molecule 0) by 4 weights
    atoms = spheres([0.0, 1.0, -1.0, 0.0])
    atoms.loc[1, "y"] -= 6 * weight_overlap
    atoms.loc[2, "y"] += 50 * weight_overlap
    atoms.loc[3, ["mol", "z"]] = [0, 1.5 * D - 4 * weight_overlap]
    masses = pd.Series({1: mass, 2: mass, 3: mass})
    hits = count_hits(atoms, [1], pd.Index([2]), masses, k_n, WINDOW, g, BOX)
    # the moving body only: the spreader's 4 weights are below 5
    assert [(h["frozen"], h["other"]) for h in hits] == [(1, 2)]
    assert hits[0]["weights"] == pytest.approx(6.0, rel=1e-4)  # overlaps of 4e-11 m at 1e-4 m
    assert len(count_hits(atoms, [1], pd.Index([2]), masses, k_n, WINDOW, g / 2, BOX)) == 2
    assert count_hits(atoms, [1], pd.Index([]), masses, k_n, WINDOW, g, BOX) == []


def test_frozen_ids_are_written_as_ranges_and_a_stilled_body_keeps_all_but_its_motion():
    assert id_ranges([8, 1, 2, 3, 5, 7]) == "1:3 5 7:8"
    line = "7 1e-9 1 2 3 4 5 6 7 8 9 0.1 0.2 0.3 0.4 0.5 0.6 0 1 0"
    assert stilled(line).split() == [*line.split()[:11], *["0"] * 6, "0", "1", "0"]


def test_a_window_state_reads_back_and_averages_the_frozen_share_over_steps(tmp_path):
    state = WindowState(
        step=30, frozen=[2], rest={2: 1e-3}, frozen_sphere_steps=10.0, sphere_steps=40.0
    )
    state.write(tmp_path / "s")
    back = WindowState.read(tmp_path / "s")
    assert back == state and back.frozen_fraction == 0.25


# ---- in LAMMPS


def window_section(**values) -> dict:
    return {**TEST_CONFIG["active_window"], "enabled": True, **values}


# the test bed (settled to 1e-13 J a body) still creeps at mm/s: at rest below
# 5 cm/s here, so that the blade meets frozen bodies; any contact of a frozen
# body with a moving one counts as a hit (1e-6 weights)
FREEZING = {"rest_speed": 0.05, "ahead": 1.0, "hit_weights": 1e-6}
SLOW = {**TEST_CONFIG["sweep"][-1], "velocity": 0.1}
BOX_Y = [2.0, 8.0]  # [D], of the 14 D test bed


def freezing(rough_bed, out, **window) -> dict:
    """A freezing run's arguments: SLOW on the rough base, the window
    FREEZING with `window`'s settings over it."""
    return rod_blade_run(
        rough_bed,
        out,
        row=SLOW,
        domain=ROUGH,
        active_window=window_section(**FREEZING, **window),
    )


@pytest.fixture(scope="module")
def freezing_run(rough_bed, tmp_path_factory):
    """A run with the window freezing on the rough base (the default floor),
    every regroup's state kept (the checkpoint folder holds only the last):
    its summary and the kept folder."""
    from powderbed.spreaders.blade import blade_run

    folder = tmp_path_factory.mktemp("freezing")
    kept = folder / "regroups"
    kept.mkdir()
    regroup = spreading.regroup

    def keeping(checkpoints, start, end, *args, **kwargs):
        state = regroup(checkpoints, start, end, *args, **kwargs)
        for path in (state_dump(checkpoints, end), window_file(checkpoints, end)):
            shutil.copy(path, kept / path.name)
        return state

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(spreading, "regroup", keeping)
        run = blade_run(**freezing(rough_bed, folder / "run"))
    return run, folder


@pytest.mark.slow
def test_a_frozen_body_is_exactly_still_and_thaws_before_anything_reaches_it(freezing_run):
    run, folder = freezing_run
    kept = folder / "regroups"
    assert run.extra["frozen_hits"] == 0
    assert 0.05 < run.extra["frozen_fraction"] < 0.9
    steps = sorted(
        int(p.name.removeprefix("step").removesuffix(".window")) for p in kept.glob("*.window")
    )
    frozen_at = {s: set(WindowState.read(kept / f"step{s}.window").frozen) for s in steps}
    thawed = set().union(*(frozen_at[a] - frozen_at[b] for a, b in zip(steps, steps[1:])))
    assert thawed, "no frozen body thawed: the test does not reach the rule"
    checked = 0
    for start, end in zip(steps, steps[1:]):
        if not frozen_at[start]:
            continue
        a, b = (read_snapshot(kept / f"step{s}.state")[0].set_index("id") for s in (start, end))
        still = a.index[a["mol"].isin(frozen_at[start])]
        assert (a.loc[still, ["x", "y", "z"]] == b.loc[still, ["x", "y", "z"]]).all().all()
        assert (b.loc[still, ["vx", "vy", "vz"]] == 0.0).all().all()
        checked += len(still)
    assert checked > 0


@pytest.mark.slow
def test_the_window_freezes_bodies_on_the_base_and_never_the_base(freezing_run, rough_bed):
    """On the rough base no hit, bodies freeze, the base's spheres (molecule
    0, their own atom type) are never among the frozen bodies nor in the way
    of a freeze, and they end the run where they were placed."""
    from powderbed.dem.summaries import BedSummary

    run, folder = freezing_run
    assert run.extra["frozen_hits"] == 0
    assert run.extra["frozen_fraction"] > 0.05
    summary = BedSummary.read(rough_bed / "bed.json")
    frozen = set(WindowState.read(folder / "run" / spreading.WINDOW_SUMMARY).frozen)
    assert frozen <= set(range(1, summary.n_bodies + 1))
    np.testing.assert_array_equal(
        base_centres(folder / "run" / spreading.FINAL_DUMP, summary.base_type),
        base_centres(rough_bed / "bed.dump", summary.base_type),
    )


@pytest.mark.slow
def test_a_run_that_ends_early_measures_the_box_of_the_run_to_its_end(
    freezing_run, rough_bed, tmp_path
):
    """The same run, ending once the box's bodies are frozen and the blade's
    rear is 2 D past the box: the same digits until then, so the box's
    bodies where the whole run leaves them, and their measures. Not always the
    box's phi_s: its Voronoi cells reach the bodies beyond the box's far end,
    which still move (within 2 D of it up to 0.19 D here, 0.15 D on the smooth
    test bed), and on the smooth bed it differed in the 8th digit
    (docs/performance.md, "Early end"; CHANGELOG)."""
    from powderbed.analysis.bed import measure_spread
    from powderbed.dem.summaries import BedSummary
    from powderbed.spreaders.blade import blade_run

    full, folder = freezing_run
    window = {"early_end": True, "early_end_margin": 2.0, "box_y": BOX_Y}
    early = blade_run(**freezing(rough_bed, tmp_path / "early", **window))
    assert early.steps < 0.95 * full.steps
    end = WindowState.read(tmp_path / "early" / spreading.WINDOW_SUMMARY)
    bed = BedSummary.read(rough_bed / "bed.json")
    assert end.early_end_steps == [end.step] and end.step == bed.restart_step + early.steps
    finals = [
        read_snapshot(f / spreading.FINAL_DUMP)[0] for f in (folder / "run", tmp_path / "early")
    ]
    y = finals[0]["y"] / D
    reaching = finals[0].loc[(y + 0.5 > BOX_Y[0]) & (y - 0.5 < BOX_Y[1]), "mol"].unique()
    at_end = [f[f["mol"].isin(reaching)].set_index("id")[["x", "y", "z"]] for f in finals]
    assert len(reaching) > 10 and at_end[0].equals(at_end[1].loc[at_end[0].index])
    analysis = {**TEST_CONFIG["analysis"], "box": {"y": BOX_Y, "depth_below_surface": 0.0}}
    measured = [measure_spread(f, analysis, D) for f in (folder / "run", tmp_path / "early")]
    for key in ("phi_layer_gap", "epsilon", "n_bodies"):
        assert measured[0][key] == pytest.approx(measured[1][key], rel=1e-8), key


@pytest.mark.slow
def test_a_window_where_nothing_rests_repeats_the_run_without_it_digit_for_digit(rod_bed, tmp_path):
    """Nothing is ever below 1e-12 m/s, so nothing freezes; the run without
    the window is cut where the window regroups (a restart changes digits)."""
    from powderbed.dem.summaries import BedSummary
    from powderbed.spreaders.blade import blade_run

    row = TEST_CONFIG["sweep"][-1]
    window = window_section(rest_speed=1e-12)
    bed = BedSummary.read(rod_bed / "bed.json")
    dt = TEST_CONFIG["contact"]["timestep_fraction"] * bed.collision_time
    every = ActiveWindow.from_config(window, D).interval_steps(dt)
    on = blade_run(**rod_blade_run(rod_bed, tmp_path / "on", row=row, active_window=window))
    off = blade_run(
        **rod_blade_run(
            rod_bed,
            tmp_path / "off",
            row=row,
            run={**TEST_CONFIG["run"], "checkpoint_steps": every},
        )
    )
    assert filecmp.cmp(tmp_path / "on/final.dump", tmp_path / "off/final.dump", shallow=False)
    timing = {"wall_seconds", "atom_steps_per_second"}
    assert {k: v for k, v in on.to_dict().items() if k not in timing} == {
        k: v for k, v in off.to_dict().items() if k not in timing
    }
    assert on.extra["frozen_fraction"] == 0.0


@pytest.mark.slow
def test_a_window_run_killed_after_a_regroup_resumes_to_the_uninterrupted_result(
    freezing_run, rough_bed, tmp_path, monkeypatch
):
    """Killed just after its 20th regroup wrote the next segment's groups, and
    before the checkpoint is marked finished, the run resumes from the
    checkpoint before with the groups it had (the snakemake kill of each long
    rule is tests/test_checkpoint.py's)."""
    from powderbed.spreaders.blade import blade_run

    regroup, calls = spreading.regroup, []

    def killed(*args, **kwargs):
        state = regroup(*args, **kwargs)
        calls.append(state.step)
        if len(calls) == 20:
            raise KeyboardInterrupt
        return state

    args = freezing(rough_bed, tmp_path / "run")
    with monkeypatch.context() as patch:
        patch.setattr(spreading, "regroup", killed)
        with pytest.raises(KeyboardInterrupt):
            blade_run(**args)
    resumed = blade_run(**args)
    full, folder = freezing_run
    assert resumed.resumed_from_step is not None and resumed.resumed_from_step < calls[-1]
    assert filecmp.cmp(tmp_path / "run/final.dump", folder / "run/final.dump", shallow=False)
    assert resumed.extra == full.extra
