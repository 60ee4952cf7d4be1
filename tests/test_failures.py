"""LAMMPS failures surface with LAMMPS's own message, and leave nothing that
looks complete."""

import copy
import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from powderbed.dem.dump import read_dump
from powderbed.dem.engine import LammpsError, lammps_binary, lammps_command, run_lammps
from tests.conftest import TEST_CONFIG, D
from tests.workflow_run import snakemake


@pytest.mark.slow
def test_lost_atoms_raise_with_lammps_message(tmp_path):
    deck = tmp_path / "in.lost"
    deck.write_text(
        "\n".join(
            [
                "units si",
                "atom_style sphere",
                "boundary f f f",
                f"region b block 0 {10 * D} 0 {10 * D} 0 {10 * D}",
                "create_box 1 b",
                f"create_atoms 1 single {5 * D} {5 * D} {9.9 * D}",
                f"set atom 1 diameter {D} density 1300",
                "velocity all set 0 0 100.0",
                "fix 1 all nve/sphere",
                "timestep 1e-6",
                "thermo 10",
                "run 100",
            ]
        )
    )
    with pytest.raises(LammpsError, match="Lost atoms"):
        run_lammps(deck, tmp_path / "log.lammps")
    assert "ERROR" in (tmp_path / "log.lammps").read_text()


def test_dump_with_non_numeric_coordinates_is_refused(tmp_path):
    (tmp_path / "nan.dump").write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff ff\n"
        "0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 nan 0.5 0.5 0.1\n"
    )
    with pytest.raises(ValueError, match="non-numeric"):
        read_dump(tmp_path / "nan.dump")


@pytest.mark.slow
def test_bed_that_does_not_settle_fails_its_rule_and_writes_no_bed(tmp_path):
    config = copy.deepcopy(TEST_CONFIG)
    config["bed"]["max_settle_time"] = 2.0e-4
    proc = snakemake(tmp_path, config, "--cores", "1", "results/beds/rods/seed4242/bed.json")
    assert proc.returncode != 0
    log = (tmp_path / "results/logs/rainfall_bed/rods_seed4242.log").read_text()
    assert "did not settle" in log and "ERROR" in log
    assert not (tmp_path / "results/beds/rods/seed4242/bed.restart").exists()
    assert not (tmp_path / "results/beds/rods/seed4242/bed.json").exists()
    assert not np.any([p.name == "bed.dump" for p in (tmp_path / "results").rglob("*")])


def test_lammps_runs_under_the_launcher_the_rule_asks_for(tmp_path):
    """One rank runs `lmp` itself; more run under the environment's MPICH
    mpiexec; a cluster launcher (the SLURM profile's srun) takes the ranks."""
    deck, log = tmp_path / "in.x", tmp_path / "log.x"
    lmp = str(lammps_binary())
    assert lammps_command(deck, log, 1)[0] == lmp
    local = lammps_command(deck, log, 2)
    assert local[:3] == [str(Path(sys.prefix) / "bin" / "mpiexec"), "-n", "2"] and local[3] == lmp
    assert lammps_command(deck, log, 4, "srun")[:4] == ["srun", "-n", "4", lmp]


@pytest.mark.slow
def test_blow_up_guard_stops_a_run_far_beyond_the_collision_time(tmp_path, rod_bed):
    """A settled bed spread with a timestep 10 x its own (half the collision
    time, where the contact integration is unstable) stops within three
    thermo intervals with the guard's message, not at the end of the run."""
    from powderbed.spreaders.blade import blade_run
    from tests.conftest import rod_blade_run

    bed = tmp_path / "bed"
    bed.mkdir()
    for name in ("bed.restart", "bed.restart.rigid", "bed.dump"):
        (bed / name).write_bytes((rod_bed / name).read_bytes())
    summary = json.loads((rod_bed / "bed.json").read_text())
    # the test-only override: the spreading run takes its fraction of the
    # bed's collision time
    summary["collision_time"] *= 10.0
    (bed / "bed.json").write_text(json.dumps(summary))
    timestep = TEST_CONFIG["contact"]["timestep_fraction"] * summary["collision_time"]
    run = TEST_CONFIG["run"]
    (tmp_path / "run").mkdir()
    with pytest.raises(LammpsError, match="blow-up guard, step") as caught:
        blade_run(**rod_blade_run(bed, tmp_path / "run"))
    message = str(caught.value)
    assert "timestep too long" in message and "Fix halt condition" in message
    step = int(re.search(r"blow-up guard, step (\d+)", message).group(1))
    thermo_every = round(run["thermo_interval"] / timestep)
    assert step - summary["restart_step"] <= 3 * thermo_every, message
    assert not (tmp_path / "run" / "final.dump").exists()


def test_guard_says_which_bound_a_halt_crossed():
    from powderbed.dem.guard import SPEED_FACTOR, Guard

    guard = Guard(0.1, "the blade", 1e-9, 100, check_every=10)
    assert f"> {guard.max_speed:.10g}" in "\n".join(guard.commands())
    assert guard.max_speed == pytest.approx(SPEED_FACTOR * 0.1)
    lammps = LammpsError(
        "LAMMPS failed\nERROR: Fix halt condition for fix-id guard_speed met on step 1200 "
        "with value 5.5"
    )
    said = str(guard.explain(lammps))
    assert said.startswith("blow-up guard, step 1200: the fastest sphere moves at 5.5 m/s")
    assert "the blade" in said and "Fix halt condition" in said
    lost = LammpsError("ERROR on proc 0: Rigid body atoms 68 69 missing on proc 0 at step 80397")
    assert str(guard.explain(lost)).startswith("blow-up, step 80397: spheres moved farther")
    other = LammpsError("ERROR: Cannot open restart file bed.restart")
    assert guard.explain(other) is other
