"""The shear-flow scene on real LAMMPS: Lees-Edwards remapping of a rod that
crosses the sheared boundary, Eq. 7 against LAMMPS's own pressure, and
Bagnold scaling in the dilute inertial regime."""

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

from powderbed.analysis.rheology import read_stress_series, steady_stress
from powderbed.dem import shear
from powderbed.dem.checkpoint import Segment
from powderbed.dem.guard import Guard
from powderbed.dem.scene import Scene
from powderbed.dem.shear.deck import ASSEMBLY_DATA, ShearPlan, shear_deck
from powderbed.dem.shear.lattice import Assembly, write_assembly_data
from powderbed.grains.rods import rod_template
from tests.conftest import RHO, D

pytestmark = pytest.mark.slow  # real LAMMPS

CONTACT = {
    "k_n": 1500.0,
    "restitution": 0.5,
    "kt_over_kn": 2 / 7,
    "gammat_over_gamman": 0.5,
    "friction": 0.5,
    "rolling_friction": 0.005,
    "timestep_fraction": 0.05,
}
SCENE = Scene.from_config({"sphere_diameter": D, "density": RHO, "gravity": 0.0}, CONTACT)
BOX = 10 * D
GAMMA_DOT = 100.0  # 1/s: the boundary jump gamma-dot L_y is 0.1 m/s
V_Y = 0.2  # m/s, the rod crosses the top boundary after ~0.7 ms


def _rod_crossing_top(lmp, paper_contact, bonded: bool):
    """A 3-sphere rod lying along y just below the top of a sheared box,
    moving up with the local flow; returns a function that runs `steps` and
    gives the rod's velocity about the flow (v_x - gamma-dot (y - ylo),
    the same in every periodic image), per sphere, and the spheres' y."""
    rod = rod_template(2.0, D, 0.5, RHO)
    centres = rod.centres[:, [1, 0, 2]] + np.array([BOX / 2, BOX - 1.5 * D, BOX / 2])
    y_c = BOX - 1.5 * D
    v = np.array([[GAMMA_DOT * y_c, V_Y, 0.0]])
    if bonded:
        a = Assembly(centres, np.zeros(3, int), np.zeros(1, int), v, BOX, rod.props.volume)
        lmp_dir = Path(tempfile.mkdtemp())
        write_assembly_data(lmp_dir / ASSEMBLY_DATA, a, [rod])
        bonds = shear.BondModel(3.0)
        dt = shear.shear_timestep([rod], paper_contact, bonds, 0.05)
        plan = ShearPlan(
            bonds=bonds,
            body_masses=[rod.props.mass],
            sphere_counts=[3],
            timestep=dt,
            box=BOX,
            compression_steps=0,
            shear_steps=0,
            shear_rate=GAMMA_DOT,
            sample_every=1000,
        )
        deck = shear_deck(
            SCENE,
            plan,
            # the shear set up, no step run: the test steps it itself
            Segment(first=0, start=0, end=0, last=0, restart=None),
            stress_file=str(lmp_dir / "stress.txt"),
            guard=Guard(GAMMA_DOT * BOX, "the shear flow", rod.props.mass, 1, check_every=100),
        )
        # the deck reads its assembly from the folder it runs in
        here = os.getcwd()
        os.chdir(lmp_dir)
        try:
            lmp.commands_string(deck)
        finally:
            os.chdir(here)
        # translation only (the deck gave each sphere the flow at its own y)
        lmp.command(f"velocity all set {v[0, 0]} {V_Y} 0 units box")
    else:
        dt = paper_contact.timestep(rod.props.mass, 0.05)
        lmp.commands_list(
            [
                "units si",
                "atom_style sphere",
                "atom_modify map array",
                "boundary p p p",
                "fix mol all property/atom mol ghost yes",
                f"region box prism 0 {BOX} 0 {BOX} 0 {BOX} 0 0 0 units box",
                "create_box 1 box",
                *(f"create_atoms 1 single {x} {y} {z} units box" for x, y, z in centres),
                "set atom * mol 1",
                f"set atom * diameter {D} density {RHO}",
                *paper_contact.pair_commands(),
                "comm_modify vel yes",
                "neigh_modify exclude molecule/intra all",
                f"timestep {dt}",
                "thermo_style custom step",
                f"velocity all set {v[0, 0]} {V_Y} 0 units box",
                # rigid fix first, then the box-changing fix, as LAMMPS asks
                "fix bodies all rigid/small molecule",
                f"fix shear all deform 1 xy erate {GAMMA_DOT} remap v",
            ]
        )

    def advance(steps: int):
        lmp.command(f"run {steps} post no")
        order = np.argsort(lmp.numpy.extract_atom("id")[:3])
        x = lmp.numpy.extract_atom("x")[:3][order]
        vx = lmp.numpy.extract_atom("v")[:3, 0][order]
        return vx - GAMMA_DOT * x[:, 1], x[:, 1]

    return advance, dt


def _track(advance, dt, duration=1.4e-3, samples=14):
    """Velocities about the flow relative to their start, and y, over time."""
    steps = int(duration / samples / dt)
    start, _ = advance(0)
    times, rel, ys = [], [], []
    for k in range(samples):
        u, y = advance(steps)
        times.append((k + 1) * steps * dt)
        rel.append(u - start)
        ys.append(y)
    return np.array(times), np.array(rel), np.array(ys)


def test_bonded_rod_keeps_its_velocity_about_the_flow_across_the_sheared_boundary(
    lmp, paper_contact
):
    advance, dt = _rod_crossing_top(lmp, paper_contact, bonded=True)
    t, rel, y = _track(advance, dt)
    # it crossed, and straddled the boundary on the way (spheres on both sides)
    assert (y > BOX / 2).all(axis=1)[0] and (y < BOX / 2).all(axis=1)[-1]
    assert ((y < BOX / 2).any(axis=1) & (y > BOX / 2).any(axis=1)).any()
    # in free flight v is constant, so v_x - gamma-dot y drifts by -gamma-dot V_y t
    expected = -GAMMA_DOT * V_Y * t
    jump = GAMMA_DOT * BOX
    assert np.abs(rel - expected[:, None]).max() < 1e-3 * jump


def test_rigid_small_is_not_remapped_across_the_sheared_boundary(lmp, paper_contact):
    """Why the shear study bonds its rods: rigid/small's body velocity is not
    shifted when the body crosses. Within one run it keeps its value, off by
    the whole jump; here, run in pieces, each piece re-reads it from the
    spheres, of which those already across were remapped (a third of the
    jump for one of three). If a LAMMPS update fixes this, this test fails
    and rigid rods can come back."""
    advance, dt = _rod_crossing_top(lmp, paper_contact, bonded=False)
    t, rel, y = _track(advance, dt)
    assert (y < BOX / 2).all(axis=1).any()
    error = np.abs(rel - (-GAMMA_DOT * V_Y * t)[:, None]).max()
    assert error > 0.25 * GAMMA_DOT * BOX


def _run(tmp_path, templates, fractions, phi, rate, lattice=4, strain=2.0):
    shear_cfg = {
        "lattice": lattice,
        "strain": strain,
        "sample_strain": 0.01,
        "bond_stiffness": 3.0,
        "initial_velocity": 1.0,
        "seed": 5,
    }
    out = tmp_path / f"phi{phi}_rate{rate}"
    info = shear.shear_flow(
        SCENE,
        templates,
        fractions,
        shear.ShearSettings.from_config(shear_cfg),
        phi,
        rate,
        out,
    )
    return info, read_stress_series(out / "stress.txt")


def test_eq7_is_lammps_pressure_for_single_spheres(tmp_path):
    """For bodies of one sphere the centre of mass is the sphere: Eq. 7's
    collisional plus kinetic parts must be LAMMPS's pressure (its virial plus
    the kinetic part about the streaming profile), sample by sample."""
    sphere = rod_template(1.0, D, 0.5, RHO)
    _, s = _run(tmp_path, [sphere], [1.0], phi=0.55, rate=2000.0, strain=0.5)
    assert len(s) > 40 and s["coll_xx"].abs().max() > 10 * s["kin_xx"].abs().max()
    scale = s["pressure_lammps"].abs().max()
    for c in ("xx", "yy", "zz", "xy", "xz", "yz"):
        eq7 = s[f"coll_{c}"] + s[f"kin_{c}"]
        # fix ave/time writes 6 significant digits
        assert np.abs(eq7 - s[f"lammps_{c}"]).max() < 1e-5 * scale, c


ROD_MIX = [(1.5, 0.5), (2.0, 0.3), (2.5, 0.2)]


@pytest.fixture(scope="module")
def dilute_runs(tmp_path_factory):
    """The rod mix at phi = 0.3, at two shear rates a factor 2 apart."""
    tmp = tmp_path_factory.mktemp("dilute")
    templates = [rod_template(a, D, 0.5, RHO) for a, _ in ROD_MIX]
    fractions = [f for _, f in ROD_MIX]
    # 64 rods fluctuate strongly: 8 strain units make the averages stable
    return [_run(tmp, templates, fractions, 0.3, rate, strain=8.0) for rate in (2000.0, 4000.0)]


def test_pressure_follows_bagnold_scaling_in_the_dilute_inertial_regime(dilute_runs):
    """One realisation's exponent: over 12 lattice seeds of this scene it is
    1.96 +/- 0.13 (sd; 1.78-2.25) and none fails, but a normal fit puts about
    7 % of realisations outside 2 +/- 0.25: a change to the decks makes this
    fail by chance about once in 14 (benchmarks/shear_test_reliability.py,
    retired; it runs in a worktree of 883a42b, `git worktree add W 883a42b`)."""
    (_, slow), (_, fast) = dilute_runs
    p_slow, p_fast = steady_stress(slow)["pressure"], steady_stress(fast)["pressure"]
    exponent = np.log(p_fast / p_slow) / np.log(2.0)
    # hard-particle limit (gamma-dot t_c < 0.01 here): P ~ gamma-dot^2
    assert exponent == pytest.approx(2.0, abs=0.25)


def test_eq7_averages_to_lammps_pressure_for_rods(dilute_runs):
    """For rods the two differ at each instant by the spheres' motion about
    their rod's centre (sum (X_p - x_i) f_i against sum m_i w_i w_i), which
    averages to zero over a steady state: the averages agree within three
    standard errors (measured: 0.3 % and 1 % apart, errors 9 % and 6 %; over
    12 lattice seeds at most 0.18 errors apart, so a chance failure is
    remote: the same script)."""
    for _, series in dilute_runs:
        s = steady_stress(series)
        assert abs(s["pressure"] - s["pressure_lammps"]) < 3 * s["pressure_error"]
