"""A spreading run on 2 MPI ranks against the same run on 1 (real LAMMPS,
MPICH's mpiexec), by checks that hold whatever the realisation.

Summing forces in another order changes the last digits, and the flow
amplifies them: on the test scene the largest difference of a body's
position between 1 and 2 ranks grows from 5e-14 D at 100 steps and 7e-11 D
at 1000 to 4e-5 D at 3000 and 0.04 D at 10,000 (an e-fold every ~150 steps;
measured on the rod bed of seed 11, blade at 0.25 m/s, dt 1e-7 s; the test
runs the test config's 0.5 m/s). So the
two runs are compared body by body over a horizon that round-off cannot yet
have spread, and over the whole run only by what no realisation changes.
That 2 ranks give the same phi_s distribution as 1 is an ensemble statement:
`benchmarks/mpi_ensemble.py` (retired; it runs in a worktree of 883a42b, `git worktree add W 883a42b`), not a test.
"""

from pathlib import Path

import numpy as np
import pytest

from powderbed.dem.checkpoint import Segment
from powderbed.dem.engine import run_lammps
from powderbed.dem.spreading import BedInput, Pass, plan_spread
from powderbed.spreaders.blade import blade_of, blade_run
from powderbed.spreaders.runs import spreading_scene
from tests.conftest import TEST_CONFIG, rod_blade_run

pytestmark = pytest.mark.slow  # real LAMMPS

# 500 steps: round-off has grown to ~1e-12 D; a decomposition bug (a contact
# missed for one step) changes a body's velocity by ~0.1 m/s in that step
HORIZON = 500
POSITION_TOLERANCE = 1e-8  # of D
VELOCITY_TOLERANCE = 1e-7  # m/s


def _first_steps(bed: Path, out: Path, ranks: int, steps: int) -> np.ndarray:
    """The blade run's first `steps` steps, as its own first segment runs them,
    and every atom (the blade's too) sorted by id: id, x, y, z, vx, vy, vz."""
    args = rod_blade_run(bed, out)
    sections = args["sections"]
    scene = spreading_scene(sections, ranks)
    out.mkdir()
    travel = Pass.from_config(sections["spreading"], sections["domain"], scene.diameter)
    blade = blade_of(sections, args["row"])
    plan = plan_spread(scene, blade, BedInput.in_folder(bed), travel, out, bare=False)
    segment = Segment(plan.first, plan.first, plan.first + steps, plan.last, None)
    deck = plan.deck(segment) + (
        'write_dump all custom atoms.dump id x y z vx vy vz modify sort id format float "%.17g"\n'
    )
    (out / "in.first").write_text(deck)
    run_lammps(out / "in.first", out / "log.lammps", ranks=ranks, cwd=out)
    return np.loadtxt(out / "atoms.dump", skiprows=9)


def test_two_ranks_move_every_body_as_one_does_over_a_short_horizon(tmp_path, rod_bed):
    one = _first_steps(rod_bed, tmp_path / "one", 1, HORIZON)
    two = _first_steps(rod_bed, tmp_path / "two", 2, HORIZON)
    assert np.array_equal(one[:, 0], two[:, 0])  # the same atoms, none lost
    diameter = TEST_CONFIG["material"]["sphere_diameter"]
    moved = np.abs(one[:, 1:4] - two[:, 1:4]).max() / diameter
    faster = np.abs(one[:, 4:7] - two[:, 4:7]).max()
    print(f"after {HORIZON} steps: positions {moved:.2g} D, velocities {faster:.2g} m/s apart")
    assert moved < POSITION_TOLERANCE and faster < VELOCITY_TOLERANCE


def _whole_run(bed: Path, out: Path, ranks: int):
    """A whole blade run and its final dump's spheres: id, mol, type, x, y, z, radius."""
    out.mkdir()
    info = blade_run(**rod_blade_run(bed, out), ranks=ranks)
    assert info.ranks == ranks
    spheres = np.loadtxt(out / "final.dump", skiprows=9)
    return info, spheres[np.argsort(spheres[:, 0])]


def test_a_whole_run_on_two_ranks_keeps_every_body_and_moves_the_blade_as_on_one(tmp_path, rod_bed):
    velocity = rod_blade_run(rod_bed, tmp_path)["row"]["velocity"]
    runs = [_whole_run(rod_bed, tmp_path / f"ranks{ranks}", ranks) for ranks in (1, 2)]
    for info, spheres in runs:
        # every body poured is there, above the floor
        assert len(np.unique(spheres[:, 1])) == info.bed_bodies_poured
        assert (spheres[:, 5] > 0).all()
        # V t, t rounded up to whole steps
        travel = pytest.approx(velocity * info.duration, abs=velocity * info.timestep)
        assert info.extra["spreader_travel"] == travel
    (_, one), (_, two) = runs
    # the same spheres, each in its body, of its type and radius: the same
    # bodies and so the same mass
    assert np.array_equal(one[:, [0, 1, 2, 6]], two[:, [0, 1, 2, 6]])
