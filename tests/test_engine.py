"""Reading a LAMMPS log (powderbed.dem.engine): a thermo column over the
log's finished runs, and the steps and wall time of its loops."""

import pytest

from powderbed.dem.engine import last_thermo_value, loop_stats, thermo_values

LOG = """LAMMPS (29 Aug 2024)
thermo_style custom step temp v_x
Step Temp v_x
0 1.0 2.0
10 1.5 2.5
WARNING: a body left the box (src/fix.cpp:10)
20 2.0 3.0
Loop time of 0.125 on 1 procs for 20 steps with 100 atoms

run 10
Step Temp v_x
20 2.0 3.0
30 2.5 3.5
Loop time of 0.25 on 2 procs for 10 steps with 100 atoms

run 10
Step Temp v_x
30 2.5 3.5
40 3.0 4.0
"""


def test_a_thermo_column_is_read_over_the_finished_runs_only(tmp_path):
    """A warning inside a block is not a row, and a run cut short (no loop
    line: the job was killed) is left out, as the segment that resumes it
    writes its own log."""
    log = tmp_path / "log.lammps"
    log.write_text(LOG)
    assert thermo_values(log, "v_x") == [2.0, 2.5, 3.0, 3.0, 3.5]
    assert last_thermo_value(log, "Temp") == 2.5
    with pytest.raises(ValueError, match=r"log.lammps: no thermo column v_y"):
        thermo_values(log, "v_y")


def test_the_loops_sum_their_steps_and_wall_time(tmp_path):
    log = tmp_path / "log.lammps"
    log.write_text(LOG)
    stats = loop_stats(log)
    assert stats["steps"] == 30 and stats["wall_seconds"] == pytest.approx(0.375)
    assert stats["ranks"] == 2 and stats["atoms"] == 100
