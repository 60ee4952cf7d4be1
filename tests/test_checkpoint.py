"""Long runs in segments (real LAMMPS, small scenes): a run killed mid-way
resumes from its last checkpoint and repeats the uninterrupted run digit for
digit, and a segment started from a checkpoint carries on the state the run
had there (the blade's motion, the box's deformation, the bonds, the
velocities), as if the run had gone on in one process."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from powderbed.dem import checkpoint
from powderbed.dem.checkpoint import (
    held_checkpoints,
    outside,
    remove_checkpoints,
    resume_point,
    run_key,
    segment_ends,
)
from powderbed.spreaders.blade import blade_run
from tests.conftest import (
    ROD_SCENE,
    ROOT,
    TEST_CONFIG,
    committed_checkpoint,
    rod_blade_run,
    signed_checkpoint,
)
from tests.workflow_run import SNAKEMAKE, snakemake

# a ~25,000-step run on the small rod bed (the test config's blade and
# speed, held here: SPREAD_EVERY splits this run)
ROW = {**TEST_CONFIG["sweep"][-1], "velocity": 0.5}
# three segments of it, then one of the test config's settle after the pass
SPREAD_EVERY = 8_750
# a few hundred steps are too few for the chaos of the flow to matter, and
# enough for a lost motion or a re-applied velocity to show
PROBE_STEPS = 200


def test_segments_end_every_so_many_steps_and_at_the_end():
    assert segment_ends(10, 35, 10) == [20, 30, 35]
    assert segment_ends(10, 30, 10) == [20, 30]
    assert segment_ends(10, 35, 0) == [35]
    assert segment_ends(10, 35, 100) == [35]


def test_checkpoints_are_removed_only_when_stale_or_named(tmp_path):
    results = tmp_path / "results"
    folders = {
        "run": results / "spreading/rods/seed1/blade/n_s~2.0",
        "another config's": results / "spreading/rods/seed1/blade/n_s~3.0",
        "in a study": results / "tradeoff/dt/seed1/run",
        "killed in its first segment": results / "tradeoff/dt/seed9/run",
    }
    for name, folder in folders.items():
        if name != "killed in its first segment":
            committed_checkpoint(folder / "checkpoint", 5, "k")
        else:
            signed_checkpoint(folder / "checkpoint")
            (folder / "checkpoint/step5.restart").write_bytes(b"x" * 1000)
    # a user's folder that happens to be called so: not the project's
    (results / "notes/checkpoint").mkdir(parents=True)
    (results / "notes/checkpoint/model.txt").write_text("mine")
    held = held_checkpoints(results)
    assert [h.folder.parent for h in held] == sorted(folders.values())
    live = [folders["run"], results / "tradeoff/dt/seed1"]
    assert sorted(h.folder.parent for h in outside(held, live)) == sorted(
        [folders["another config's"], folders["killed in its first segment"]]
    )
    removed, kept = remove_checkpoints(held, named=[folders["in a study"]])
    assert sorted(h.folder.parent for h in removed) == sorted(
        [folders["in a study"], folders["killed in its first segment"]]
    )
    # the restart, its marker and the owner file (whose pid's digits vary)
    assert all(h.size == sum(f.stat().st_size for f in h.folder.iterdir()) for h, _ in kept)
    assert all(h.size > 1000 for h, _ in kept)
    assert {h.resumable_from for h, _ in kept} == {5}
    assert all("name its folder to remove it" in why for _, why in kept)
    assert [h.folder.parent for h in held_checkpoints(results)] == sorted(
        [folders["run"], folders["another config's"]]
    )
    assert (results / "notes/checkpoint/model.txt").read_text() == "mine"


def test_a_checkpoint_in_use_is_kept_and_says_why(tmp_path):
    """Stale and named, still kept: a run whose process is alive on this host
    (its first segment: no marker yet), a run on another host that wrote in
    the grace period, and every one while a Snakemake holds the lock."""
    results = tmp_path / "results"
    running, elsewhere, ended = (results / f"run{k}/checkpoint" for k in range(3))
    signed_checkpoint(running, pid=os.getpid())
    signed_checkpoint(elsewhere, host="another-node")
    signed_checkpoint(ended)
    named = [f.parent for f in (running, elsewhere, ended)]
    removed, kept = remove_checkpoints(held_checkpoints(results), named, locked=True)
    whys = [why for _, why in kept]
    assert not removed and whys[0] == f"its run is running (pid {os.getpid()})"
    assert re.fullmatch(r"its run on another-node wrote it \d+ s ago \(less than 3600 s\)", whys[1])
    assert whys[2] == "a Snakemake holds this project's lock (.snakemake/locks)"
    removed, kept = remove_checkpoints(held_checkpoints(results, grace=0.0), named)
    assert [h.folder for h in removed] == [elsewhere, ended] and [h.folder for h, _ in kept] == [
        running
    ]
    assert running.is_dir() and not elsewhere.exists()


def test_the_lock_of_the_project_is_found_from_a_config_s_root_below_results(tmp_path):
    """`checkpoints --remove results/paper` honours the lock of the project
    that results/ lies in, not only one in results/paper's parent."""
    root = tmp_path / "results/paper"
    signed_checkpoint(root / "run/checkpoint")
    (tmp_path / ".snakemake/locks").mkdir(parents=True)
    (tmp_path / ".snakemake/locks/0.input.lock").write_text("")
    proc = subprocess.run(
        [sys.executable, "-m", "powderbed", "checkpoints", "results/paper", "--remove"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "a Snakemake holds this project's lock" in proc.stdout
    assert (root / "run/checkpoint").is_dir()


def test_a_checkpoint_of_other_inputs_is_never_resumed(tmp_path):
    folder = tmp_path / "checkpoint"
    folder.mkdir()
    data = tmp_path / "input.data"
    data.write_text("atoms")
    key = run_key("deck", [data], [10, 20], tmp_path, {"ranks": 1})
    committed_checkpoint(folder, 10, key)
    assert resume_point(folder, key) == 10
    # nor one of other ranks (another domain split), after another LAMMPS, or of other code
    for context in ({"ranks": 2}, {"ranks": 1, "lammps": 20240207}, {"ranks": 1, "code": "edited"}):
        assert run_key("deck", [data], [10, 20], tmp_path, context) != key
    data.write_text("other atoms")
    assert resume_point(folder, run_key("deck", [data], [10, 20], tmp_path, {"ranks": 1})) is None
    # the other run's files go, the folder stays
    assert folder.is_dir() and not list(folder.glob("step*"))


def test_a_restart_truncated_after_its_marker_is_passed_over_and_said(tmp_path, capsys):
    """A node that dies before the restart reaches the disk: the marker
    names the restart's size and digest, so the short file is not resumed
    from; the run starts afresh and the log says why. The folder stays."""
    folder = tmp_path / "checkpoint"
    committed_checkpoint(folder, 10, "k")
    restart = folder / "step10.restart"
    restart.write_bytes(restart.read_bytes()[:400])
    assert resume_point(folder, "k") is None
    assert (
        "step 10 is damaged (step10.restart holds 400 of its 1000 bytes)" in capsys.readouterr().err
    )
    assert folder.is_dir() and not list(folder.glob("step*"))


def test_a_malformed_or_empty_marker_is_passed_over_not_fatal(tmp_path, capsys):
    """A stray `step_old.json`, a marker holding [1, 2] and an empty one (a
    node crash): the whole checkpoint before them is still resumed from, and
    listing the checkpoints does not fail."""
    folder = tmp_path / "results/run/checkpoint"
    committed_checkpoint(folder, 5, "k")
    (folder / "step_old.json").write_text("{}")
    (folder / "step7.json").write_text("[1, 2]")
    (folder / "step8.json").write_text("")
    assert resume_point(folder, "k") == 5
    err = capsys.readouterr().err
    assert "step7.json: not a whole marker" in err and "step8.json: not a whole marker" in err
    assert [h.resumable_from for h in held_checkpoints(tmp_path / "results")] == [5]


def test_a_commit_refuses_a_restart_lammps_did_not_write_and_keeps_the_one_before(tmp_path):
    folder = tmp_path / "checkpoint"
    committed_checkpoint(folder, 5, "k")
    (folder / "step10.restart").write_bytes(b"")
    with pytest.raises(RuntimeError, match="step10.restart: the restart file is missing or empty"):
        checkpoint._commit(folder, 10, "k", previous=5)
    (folder / "step10.restart").write_bytes(b"half a restart")
    with pytest.raises(RuntimeError, match="not a LAMMPS restart file"):
        checkpoint._commit(folder, 10, "k", previous=5)
    assert not (folder / "step10.json").exists()
    assert resume_point(folder, "k") == 5


def test_a_run_keeps_its_key_when_its_project_moves(tmp_path, monkeypatch):
    """The deck names files by absolute paths; the key must not."""

    def key_in(project: Path, bed: str = "bed") -> str:
        run = project / "results/spreading/run"
        run.mkdir(parents=True, exist_ok=True)
        (run / "blade.data").write_text("atoms")
        monkeypatch.chdir(project)
        deck = f"read_restart {project}/results/beds/{bed}.restart\nread_data {run}/blade.data\n"
        return run_key(deck, [run / "blade.data"], [10, 20], run, {"ranks": 1})

    assert key_in(tmp_path / "here") == key_in(tmp_path / "moved")
    # the bed, by its path in the project, is still part of the run
    assert key_in(tmp_path / "here") != key_in(tmp_path / "here", bed="other")


def _blade_run(bed: Path, out: Path, every: int) -> dict:
    """The checkpointed blade run's arguments (JSON, for a child process)."""
    run = {**TEST_CONFIG["run"], "checkpoint_steps": every}
    return rod_blade_run(bed, out, row=ROW, run=run)


def _kill_after_first_checkpoint(cmd: list[str], folder: Path, cwd: Path = ROOT) -> None:
    """Start `cmd`, and SIGKILL it with all its children (LAMMPS) once the
    first checkpoint of the run in `folder` is committed, as a node failure would."""
    proc = subprocess.Popen(
        cmd, cwd=cwd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 300
    while not list(folder.glob("step*.json")):
        assert proc.poll() is None, f"{cmd} ended before its first checkpoint"
        assert time.monotonic() < deadline, "no checkpoint within 300 s"
        time.sleep(0.02)
    time.sleep(0.3)  # into the next segment
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


RUN_LINE = re.compile(r"run (\d+) upto start (\d+) stop (\d+)")


@pytest.fixture
def recorded(monkeypatch):
    """Every segment's deck as it is run, in order; every checkpoint is kept
    (in `kept/` beside the run's own folder, which holds only the last)."""
    import powderbed.dem.checkpoint as checkpoint
    import powderbed.dem.shear.run as shear
    import powderbed.dem.spreading as spreading

    decks, run = [], checkpoint.run_lammps

    def run_lammps(deck, log, *args, cwd, **kwargs):
        decks.append(Path(deck).read_text())
        run(deck, log, *args, cwd=cwd, **kwargs)
        shutil.copytree(Path(cwd) / "checkpoint", Path(cwd) / "kept", dirs_exist_ok=True)

    monkeypatch.setattr(checkpoint, "run_lammps", run_lammps)
    for module in (spreading, shear):
        monkeypatch.setattr(module, "discard_checkpoints", lambda workdir: None)
    return decks


def _carry_on(
    deck: str, workdir: Path, name: str, from_checkpoint: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Run a segment's deck to PROBE_STEPS past the checkpoint it starts from
    or, going on in its own process, past the one it writes; every atom's
    type, position and velocity, and the box."""
    from powderbed.dem.engine import run_lammps

    lines = [ln for ln in deck.splitlines() if not ln.startswith(("log ", "write_dump"))]
    runs = [k for k, ln in enumerate(lines) if RUN_LINE.match(ln)]
    at = runs[0] if from_checkpoint else runs[-1]
    end, start, stop = map(int, RUN_LINE.match(lines[at]).groups())
    if from_checkpoint:
        lines, step = lines[:at], int(re.search(r"checkpoint of step (\d+)", deck).group(1))
    else:
        lines, step = [*lines[: at + 1], f"write_restart {workdir / 'probe.restart'}"], end
    path = workdir / f"in.{name}"
    path.write_text(
        "\n".join(
            [
                *lines,
                f"run {step + PROBE_STEPS} upto start {start} stop {stop}",
                f"write_dump all custom {name}.dump id type x y z vx vy vz "
                'modify sort id format float "%.15g"',
                'print "BOX $(xy:%.15g) $(lx:%.15g)"',
            ]
        )
        + "\n"
    )
    run_lammps(path, workdir / f"log.{name}", cwd=workdir)
    box = re.search(r"^BOX (.*)$", (workdir / f"log.{name}").read_text(), re.M).group(1)
    return np.loadtxt(workdir / f"{name}.dump", skiprows=9), np.array(box.split(), dtype=float)


def _assert_the_checkpoint_carries_on(writer: str, reader: str, workdir: Path, diameter: float):
    """The segment that wrote a checkpoint, going on in its own process, and
    the next one, from the checkpoint, agree PROBE_STEPS later."""
    on, box_on = _carry_on(writer, workdir, "going_on", from_checkpoint=False)
    shutil.copytree(workdir / "kept", workdir / "checkpoint", dirs_exist_ok=True)
    again, box_again = _carry_on(reader, workdir, "from_checkpoint", from_checkpoint=True)
    # the deformation of the box carries on (x is periodic in every scene)
    assert np.allclose(box_on, box_again, rtol=1e-12, atol=0.0), (box_on, box_again)
    assert np.array_equal(on[:, :2], again[:, :2])
    # LAMMPS does not restore the history of a few contacts across a periodic
    # boundary (newton off): their forces differ by a percent at the restart,
    # far less than a lost motion or a velocity applied twice would show
    assert np.abs(on[:, 2:5] - again[:, 2:5]).max() < 1e-3 * diameter
    assert np.abs(on[:, 5:8] - again[:, 5:8]).max() < 1e-2 * np.abs(on[:, 5:8]).max()


@pytest.mark.slow
def test_a_killed_spreading_run_resumes_and_repeats_the_uninterrupted_run(
    tmp_path, rod_bed, recorded
):
    whole = tmp_path / "whole"
    whole.mkdir()
    uninterrupted = blade_run(**_blade_run(rod_bed, whole, SPREAD_EVERY))
    assert uninterrupted.resumed_from_step is None and len(recorded) == 4
    # the blade keeps moving from where the checkpoint had it, the bed too
    d = TEST_CONFIG["material"]["sphere_diameter"]
    _assert_the_checkpoint_carries_on(recorded[0], recorded[1], whole, d)
    # the settle holds the blade where the pass left it: it travelled V t of the pass only
    assert "fix push" not in recorded[3] and "velocity blade set 0 0 0" in recorded[3]
    assert uninterrupted.extra["spreader_travel"] == pytest.approx(
        ROW["velocity"] * uninterrupted.duration, rel=1e-3
    )

    killed = tmp_path / "killed"
    killed.mkdir()
    child = (
        "import json, sys\n"
        "from powderbed.spreaders.blade import blade_run\n"
        "blade_run(**json.loads(sys.argv[1]))"
    )
    args = json.dumps(_blade_run(rod_bed, killed, SPREAD_EVERY))
    _kill_after_first_checkpoint([sys.executable, "-c", child, args], killed / "checkpoint")
    assert not (killed / "final.dump").exists() and not (killed / "run.json").exists()
    first_step = json.loads((rod_bed / "bed.json").read_text())["restart_step"]
    assert (killed / "checkpoint" / f"step{first_step + SPREAD_EVERY}.restart.rigid").exists()

    resumed = blade_run(**_blade_run(rod_bed, killed, SPREAD_EVERY))
    assert resumed.resumed_from_step == first_step + SPREAD_EVERY
    assert (killed / "final.dump").read_bytes() == (whole / "final.dump").read_bytes()
    assert resumed.steps == uninterrupted.steps
    assert "# from the checkpoint of step" in (killed / "log.lammps").read_text()


@pytest.mark.slow
def test_a_run_that_fails_while_summarising_resumes_at_its_last_segment_with_its_frames(
    tmp_path, rod_bed, monkeypatch
):
    """An error after the last segment, while the summary is made: the
    checkpoints and the frames are still there, so the run again resumes
    from its last checkpoint instead of from its start, and has every frame."""
    import powderbed.dem.spreading as spreading

    run = {**TEST_CONFIG["run"], "checkpoint_steps": SPREAD_EVERY, "snapshots": 3}
    args = rod_blade_run(rod_bed, tmp_path, row=ROW, run=run)

    def fails(log):
        raise OSError("disk full while summarising")

    with monkeypatch.context() as patch:
        patch.setattr(spreading, "loop_stats", fails)
        with pytest.raises(OSError, match="disk full"):
            blade_run(**args)
    assert not (tmp_path / "run.json").exists()
    resumed = blade_run(**args)
    first_step = json.loads((rod_bed / "bed.json").read_text())["restart_step"]
    assert resumed.resumed_from_step is not None and resumed.resumed_from_step > first_step
    assert len(list((tmp_path / "frames").glob("frame.*.dump"))) >= 3
    assert not (tmp_path / "checkpoint").exists()


@pytest.mark.slow
def test_every_checkpoint_of_a_shear_run_carries_on_compression_and_shear(tmp_path, recorded):
    from powderbed.dem.scene import Scene
    from powderbed.dem.shear import ShearSettings, shear_flow
    from powderbed.grains.rods import rod_template

    m, r = TEST_CONFIG["material"], TEST_CONFIG["rods"]
    templates = [
        rod_template(ar, m["sphere_diameter"], r["overlap"], m["density"])
        for ar in r["aspect_ratios"]
    ]
    info = shear_flow(
        Scene.from_config(m, TEST_CONFIG["contact"], checkpoint_steps=5000),
        templates,
        r["fractions"],
        ShearSettings.from_config({**TEST_CONFIG["shear"], "strain": 0.5}),
        phi=0.55,
        shear_rate=3000.0,
        out=tmp_path,
    )
    boundaries = range(5000, info.compression_steps + info.shear_steps, 5000)
    assert len(recorded) == len(boundaries) + 1
    assert any(b < info.compression_steps for b in boundaries)
    assert any(b > info.compression_steps for b in boundaries)
    for writer, reader in zip(recorded[:-1], recorded[1:]):
        _assert_the_checkpoint_carries_on(writer, reader, tmp_path, m["sphere_diameter"])


# each long rule's run of the test config, in segments of RESUME_EVERY steps
# (a 2-4 segment run each: each segment is a LAMMPS start), the blade's with frames
RESUME_EVERY = 15_000
BED_RUN = f"results/beds/rods/seed{TEST_CONFIG['bed']['seeds'][0]}"
SPREAD_RUN = BED_RUN.replace("beds", "spreading")
V = float(TEST_CONFIG["sweep"][-1]["velocity"])
LONG_RUNS = {
    "rainfall_bed": (BED_RUN, "bed.json"),
    "spread_blade": (f"{SPREAD_RUN}/blade/n_s~5.0/a_s~4.0/b_s~4.0/velocity~{V}", "run.json"),
    "spread_roller": (f"{SPREAD_RUN}/roller/velocity~{V}", "run.json"),
    "shear_flow": ("results/shear/phi~0.62/rate~2000.0", "run.json"),
}
RESUME_CONFIG = {
    **TEST_CONFIG,
    "run": {**TEST_CONFIG["run"], "checkpoint_steps": RESUME_EVERY, "snapshots": 3},
}
# what differs between two runs of the same physics: the machine's time, and
# whether a run resumed
RUN_TIME = ("wall_seconds", "atom_steps_per_second", "resumed_from_step")


def _run_files(workdir: Path, rule: str) -> dict[str, bytes]:
    """Every file a long rule's job leaves in its run's folder but its logs
    and decks, its summary without its times (NaN included, as JSON writes it)."""
    folder, summary = LONG_RUNS[rule]
    files = {}
    for path in sorted((workdir / folder).rglob("*")):
        name = path.relative_to(workdir / folder).as_posix()
        ours = "/" not in name or name.startswith("frames/")
        if path.is_file() and ours and not name.startswith(("log.", "in.")):
            files[name] = path.read_bytes()
    values = json.loads(files.pop(summary))
    files[summary] = json.dumps({k: v for k, v in values.items() if k not in RUN_TIME}).encode()
    return files


@pytest.fixture(scope="module")
def uninterrupted_workflow(tmp_path_factory):
    """The long rules' runs of RESUME_CONFIG, never stopped."""
    workdir = tmp_path_factory.mktemp("whole")
    targets = [f"{folder}/{summary}" for folder, summary in LONG_RUNS.values()]
    done = snakemake(workdir, RESUME_CONFIG, "--cores", "2", *targets)
    assert done.returncode == 0, done.stderr[-3000:]
    return workdir


@pytest.mark.slow
def test_every_long_rule_killed_under_snakemake_resumes_to_the_uninterrupted_result(
    tmp_path, uninterrupted_workflow
):
    """Each long rule's `snakemake` killed with its job in the segment after
    the first checkpoint, unlocked and run again with --rerun-incomplete: its
    summary (but the times) and every output match the uninterrupted run's,
    byte for byte; the spreading runs are made on the resumed bed. Between
    the blade's kill and its resume the project moves to another folder."""
    workdir = tmp_path / "killed"
    workdir.mkdir()
    (workdir / "config.yaml").write_text(yaml.safe_dump(RESUME_CONFIG))
    for rule, (folder, summary) in LONG_RUNS.items():
        target = f"{folder}/{summary}"
        cmd = [
            *SNAKEMAKE,
            "--directory",
            str(workdir),
            "--configfile",
            str(workdir / "config.yaml"),
            "--cores",
            "1",
            target,
        ]
        _kill_after_first_checkpoint(cmd, workdir / folder / "checkpoint")
        assert not (workdir / target).exists(), rule
        if rule == "spread_blade":
            moved = tmp_path / "moved"
            workdir.rename(moved)
            workdir = moved
        assert snakemake(workdir, RESUME_CONFIG, "--unlock").returncode == 0
        again = snakemake(workdir, RESUME_CONFIG, "--cores", "1", "--rerun-incomplete", target)
        assert again.returncode == 0, again.stderr[-3000:]
        # only the killed job ran again
        assert f"rule {rule}:" in again.stdout + again.stderr
        resumed = json.loads((workdir / target).read_text())
        if rule != "rainfall_bed":
            assert resumed["resumed_from_step"] is not None, rule
        assert "# from the checkpoint of step" in (workdir / folder / "log.lammps").read_text()
        ours, theirs = _run_files(workdir, rule), _run_files(uninterrupted_workflow, rule)
        assert sorted(ours) == sorted(theirs), rule
        for name in theirs:
            assert ours[name] == theirs[name], f"{rule}: {name}"
        if rule == "spread_blade":
            assert len([n for n in ours if n.startswith("frames/")]) >= 3


def _pour_args(out: Path, rods: list[Path], every: int) -> dict:
    """A checkpointed pour of the test suite's rod bed (JSON, for a child process)."""
    sections = {
        "material": TEST_CONFIG["material"],
        "contact": TEST_CONFIG["contact"],
        "domain": ROD_SCENE["domain"],
        "bed": {**ROD_SCENE["bed"], "seed": 11},
    }
    fractions = TEST_CONFIG["rods"]["fractions"]
    return {
        "sections": sections,
        "template_files": [str(r) for r in rods],
        "fractions": fractions,
        "out": str(out),
        "checkpoint_steps": every,
    }


POUR_EVERY = 10_000


@pytest.mark.slow
def test_a_killed_pour_resumes_and_repeats_the_uninterrupted_pour(tmp_path, rods):
    from powderbed.dem.rainfall import pour_bed

    uninterrupted = tmp_path / "whole"
    whole = pour_bed(**_pour_args(uninterrupted, rods, POUR_EVERY))
    assert whole.steps > 2 * POUR_EVERY  # it settled in the third segment or later
    assert whole.restart_step == whole.steps
    assert not (uninterrupted / "checkpoint").exists()

    killed = tmp_path / "killed"
    child = (
        "import json, sys\n"
        "from powderbed.dem.rainfall import pour_bed\n"
        "pour_bed(**json.loads(sys.argv[1]))"
    )
    args = json.dumps(_pour_args(killed, rods, POUR_EVERY))
    _kill_after_first_checkpoint([sys.executable, "-c", child, args], killed / "checkpoint")
    assert not (killed / "bed.restart").exists() and not (killed / "bed.json").exists()

    resumed = pour_bed(**_pour_args(killed, rods, POUR_EVERY))
    assert "# from the checkpoint of step" in (killed / "log.lammps").read_text()
    assert (killed / "bed.dump").read_bytes() == (uninterrupted / "bed.dump").read_bytes()
    assert resumed.steps == whole.steps and resumed.restart_step == whole.restart_step


@pytest.mark.slow
def test_checkpoints_remove_during_a_running_workflow_job_leaves_it_to_finish(tmp_path):
    """`powderbed checkpoints --remove` while Snakemake pours a bed (its first
    segment: no segment finished, the folder looks stale): the folder is
    kept, saying why, and the job finishes."""
    workdir = tmp_path / "project"
    workdir.mkdir()
    (workdir / "config.yaml").write_text(yaml.safe_dump(RESUME_CONFIG))
    target = f"{BED_RUN}/bed.json"
    cmd = [*SNAKEMAKE, "--directory", str(workdir), "--configfile", str(workdir / "config.yaml")]
    job = subprocess.Popen(
        [*cmd, "--cores", "1", target], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    owner = workdir / BED_RUN / "checkpoint" / checkpoint.OWNER
    deadline = time.monotonic() + 300
    while not owner.exists():
        assert job.poll() is None, "the job ended before its run started"
        assert time.monotonic() < deadline, "no checkpoint folder within 300 s"
        time.sleep(0.05)
    remove = subprocess.run(
        [sys.executable, "-m", "powderbed", "checkpoints", "--remove"],
        cwd=workdir,
        capture_output=True,
        text=True,
        check=True,
    )
    assert "kept" in remove.stdout and "removed" not in remove.stdout
    assert job.wait(timeout=600) == 0, job.stderr.read()[-3000:]
    assert (workdir / target).exists()
