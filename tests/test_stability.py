"""Stability at the extremes the config allows (real LAMMPS, small scenes):
the timestep at the edge of its covered fraction of t_c conserves energy in
an undamped gas; the most concave and the most rectangular blade, the
shortest and the longest head, the highest speed and a gap of one diameter
spread a bed with no body lost and no blow-up (the guard of every run would
stop it); grains at S_F = 1 (hundreds of spheres each) pour and settle."""

import json
import math

import numpy as np
import pytest

from powderbed.dem.contact import ContactModel
from powderbed.dem.dump import read_dump
from powderbed.fidelity import KNOB_RANGES
from powderbed.spreaders.blade import blade_run
from tests.conftest import RHO, ROD_SCENE, TEST_CONFIG, D, rod_blade_run

pytestmark = pytest.mark.slow  # real LAMMPS

EDGE_FRACTION = KNOB_RANGES["contact.timestep_fraction"][1]
# the relative drift of the kinetic energy between contact-free moments that
# the edge timestep may leave over the gas test's ~5000 collisions (measured
# 0.9 % at 0.1 t_c, 0.08 % at 0.05, 0.03 % at 0.025: a random walk of the
# error each contact makes by starting and ending inside a step)
ENERGY_DRIFT = 2e-2


def test_edge_timestep_keeps_the_energy_of_an_undamped_gas(lmp):
    """64 spheres, periodic box, restitution 1, no friction, no gravity, dt =
    the covered edge of t_c: the kinetic energy whenever no two spheres touch
    (all the energy is kinetic then) drifts by less than ENERGY_DRIFT over
    the run's collisions."""
    model = ContactModel(
        k_n=1500.0,
        restitution=1.0,
        kt_over_kn=0.0,
        gammat_over_gamman=0.0,
        friction=0.0,
        rolling_friction=0.0,
    )
    mass = RHO * math.pi / 6.0 * D**3
    dt = model.timestep(mass, EDGE_FRACTION)
    box = 8 * D  # 64 spheres 2 D apart: solid fraction 6.5 %, binary collisions
    lmp.commands_list(
        [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "boundary p p p",
            "comm_modify vel yes",
            f"region box block 0 {box} 0 {box} 0 {box} units box",
            "create_box 1 box",
            f"lattice sc {2 * D} origin 0.5 0.5 0.5",
            "create_atoms 1 box",
            f"set type 1 diameter {D} density {RHO}",
            # ~1 m/s, a blade's speed ten times over: overlaps of 0.5 % of D
            f"velocity all create {mass / 1.380649e-23:.6g} 7 dist gaussian mom yes",
            *model.pair_commands(),
            f"neighbor {0.2 * D} bin",
            "neigh_modify delay 0 every 1 check yes",
            f"timestep {dt}",
            "fix integrate all nve/sphere",
            "compute touching all contact/atom",
            "compute contacts all reduce sum c_touching",
            "variable touching equal c_contacts",
            "variable ke equal ke",
            "thermo_style custom step ke c_contacts",
            "thermo 0",
            "run 0",
        ]
    )
    ke0 = lmp.extract_variable("ke")
    speed = math.sqrt(2 * ke0 / (64 * mass))
    # 100,000 steps in blocks of 50; a collision lasts t_c = 1 / EDGE_FRACTION steps
    free, pair_samples = [ke0], 0
    for _ in range(2000):
        lmp.command("run 50 post no")
        touching = lmp.extract_variable("touching")
        pair_samples += touching / 2
        if touching == 0:
            free.append(lmp.extract_variable("ke"))
    collisions = pair_samples * 50 * EDGE_FRACTION
    free = np.array(free)
    drift = np.abs(free - ke0).max() / ke0
    print(f"{collisions:.0f} collisions, {len(free)} contact-free samples, drift {drift:.2e}")
    assert speed > 0.5 and collisions > 1000 and len(free) > 500
    assert drift < ENERGY_DRIFT


@pytest.mark.parametrize(
    "case",
    [
        # the most concave head (cusps at its ends), the shortest head, the
        # finest blade spheres, five times the paper's highest speed
        {"n_s": 0.5, "a_s": 10.0, "b_s": 10.0, "velocity": 0.5, "gap": 4.0, "blade": (0.5, 0.25)},
        # the most rectangular and the longest head of the paper, a gap of one
        # diameter, the coarsest blade spheres, ten times the paper's highest speed
        {"n_s": 15.0, "a_s": 100.0, "b_s": 50.0, "velocity": 1.0, "gap": 1.0, "blade": (2.0, 1.0)},
    ],
    ids=["concave-short-fine", "rectangular-long-gap1-fast"],
)
def test_extreme_blades_spread_the_bed_with_no_body_lost(tmp_path, rod_bed, case):
    """The run ends (the guard stops a blow-up, `thermo_modify lost error` a
    lost body) and every poured body is in the final bed."""
    diameter, spacing = case["blade"]
    blade = {
        "top": case["gap"] + case["b_s"] + 8.0,
        "sphere_diameter": diameter,
        "sphere_spacing": spacing,
    }
    info = blade_run(
        **rod_blade_run(
            rod_bed,
            tmp_path,
            row=case,
            spreading={**ROD_SCENE["spreading"], "gap": case["gap"]},
            blade=blade,
        )
    )
    poured = json.loads((rod_bed / "bed.json").read_text())["n_bodies"]
    final = read_dump(tmp_path / "final.dump").spheres
    assert final["body"].nunique() == poured
    d = TEST_CONFIG["material"]["sphere_diameter"]
    # none pushed through the wall (at 1 m/s bodies the flat face hits fly
    # off ballistically, up to V^2 / 2g = 500 D: no bound on height)
    assert (final["z"] - final["radius"]).min() > -0.05 * d
    assert info.steps > 0 and info.spreader["n_blade_spheres"] > 0


def test_grains_at_the_finest_smoothing_pour_and_settle(tmp_path):
    """S_F = 1, the finest MSA (every boundary cell its own sphere: hundreds
    per grain), poured and settled with the guard on: no body lost."""
    from PIL import Image

    from powderbed.dem.rainfall import pour_bed
    from powderbed.grains.grain import msa_report
    from powderbed.grains.molecule import write_molecule
    from powderbed.grains.sem import reconstruct, synthetic_sem

    png = tmp_path / "grain.png"
    Image.fromarray(synthetic_sem(seed=3)).save(png)
    lo = KNOB_RANGES["grains.smoothing"][0]
    template, _ = msa_report(reconstruct(png, 2 * D), 30, lo, RHO, "grain")
    assert len(template.centres) >= 200
    mol = tmp_path / "grain.mol"
    write_molecule(mol, template)
    out = tmp_path / "bed"
    domain = {
        "width": KNOB_RANGES["domain.width"][0],
        "bed_length": KNOB_RANGES["domain.bed_length"][0],
        "floor": "smooth",
    }
    sections = {
        "material": TEST_CONFIG["material"],
        "contact": TEST_CONFIG["contact"],
        "domain": domain,
        # settled at the loosest covered threshold: stability, not packing, is tested
        "bed": {
            **TEST_CONFIG["bed"],
            "seed": TEST_CONFIG["bed"]["seeds"][0],
            "thickness": 1.0,
            "ke_per_body": KNOB_RANGES["bed.ke_per_body"][1],
        },
    }
    info = pour_bed(sections, [mol], [1.0], out)
    print(
        f"{info.n_bodies} grains of {len(template.centres)} spheres settled in {info.settle_time:.3g} s"
    )
    assert info.atoms == info.n_bodies * len(template.centres)
    assert read_dump(out / "bed.dump").spheres["body"].nunique() == info.n_bodies


@pytest.mark.slow
def test_a_run_asked_for_frames_dumps_them_along_its_pass_and_draws_the_strip(tmp_path, rod_bed):
    """`run.snapshots` = 3: frames evenly over the run's steps, the blade
    further along in each, and a strip with a row per frame and the final bed."""
    from PIL import Image

    from powderbed.analysis.bed import measure_spread
    from powderbed.figures.snapshot import plot_frames

    run = {**TEST_CONFIG["run"], "snapshots": 3}
    info = blade_run(**rod_blade_run(rod_bed, tmp_path, run=run))
    frames = sorted(
        (tmp_path / "frames").glob("frame.*.dump"), key=lambda p: int(p.suffixes[0][1:])
    )
    steps = [read_dump(f).step for f in frames]
    assert 3 <= len(frames) <= 4 and steps == sorted(steps)
    assert steps[-1] - steps[0] >= 0.5 * info.steps
    metrics = {
        **json.loads((tmp_path / "run.json").read_text()),
        **measure_spread(
            tmp_path, TEST_CONFIG["analysis"], TEST_CONFIG["material"]["sphere_diameter"]
        ),
        "material.sphere_diameter": TEST_CONFIG["material"]["sphere_diameter"],
    }
    plot_frames([*frames, tmp_path / "final.dump"], metrics, tmp_path / "frames.png")
    strip = np.asarray(Image.open(tmp_path / "frames.png").convert("L"), dtype=float)
    one = tmp_path / "one.png"
    plot_frames([tmp_path / "final.dump"], metrics, one)
    # a row per frame and the final bed's, each at least as tall as the
    # one-row figure's row (0.6 inch of the figure, 66 pixels, is its margin)
    row = np.asarray(Image.open(one)).shape[0] - 66
    assert strip.shape[0] >= 66 + (len(frames) + 1) * row - 2
    assert (strip < 200).mean() > 0.02  # spheres in every row: far from a blank page
