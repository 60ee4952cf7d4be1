"""Long LAMMPS runs in segments that survive being killed.

A run from step `first` to `last` is cut every `every` steps into segments,
each its own LAMMPS process: the first starts from the run's input (a bed's
restart file, a data file), every other one from the restart file its
predecessor wrote. A run killed anywhere resumes at the last segment that
finished, and because an uninterrupted run goes through the very same restart
files, the resumed run repeats it digit for digit. (Continuing in one process
would not: on a restart LAMMPS recomputes the granular forces from full-step
velocities and re-diagonalises each rigid body's inertia, so a run that
restarts and one that carries on are two realisations of a chaotic flow.)

The checkpoints live in `checkpoint/` beside the run's outputs and are not
declared outputs: Snakemake deletes the outputs and the `log:` files of a
killed job before it reruns it, never this folder. So each segment writes its
LAMMPS log there too, and the run's log (a `log:` of its rule) is rebuilt from
them after every segment: a resumed run's log, and the step counts and thermo
values read from it, cover the whole run. Each finished segment leaves a
marker naming the run's key (a hash of its first deck, with the run's folder
and the working directory taken out of its paths, and of its input files'
contents), so a run whose parameters or input changed never resumes from
another run's checkpoint, and a project moved to another folder resumes its
own.
"""

import hashlib
import json
import os
import re
import shutil
import socket
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from powderbed.dem.engine import LOCAL_LAUNCHER, lammps_version, run_lammps

CHECKPOINT_DIR = "checkpoint"
# a finished segment's marker, `step{N}.json`; any other file is not one
MARKER = re.compile(r"step(\d+)\.json")
# how LAMMPS begins every restart file it writes (write_restart)
RESTART_MAGIC = b"LammpS RestartT"
# the file that makes a checkpoint folder the project's, naming the process
# that last ran in it
OWNER = "owner.json"
OWNER_TAG = "powderbed checkpoint"
# `checkpoints --remove` leaves a folder touched more recently than this (s):
# a run on another host, whose process this one cannot see, writes every segment
GRACE_SECONDS = 3600.0


@dataclass(frozen=True)
class Segment:
    """Steps `start` to `end` of a run spanning `first` to `last`."""

    first: int
    start: int
    end: int
    last: int
    restart: Path | None  # the checkpoint it starts from; None: the run's own input

    @property
    def is_last(self) -> bool:
        return self.end == self.last


def segment_ends(first: int, last: int, every: int) -> list[int]:
    """Where the segments of a run end; one segment when `every` is 0."""
    if every <= 0:
        return [last]
    return [*range(first + every, last, every), last]


def run_key(
    first_deck: str, inputs: list[Path], ends: list[int], workdir: Path, context: dict
) -> str:
    """The run's identity: its deck, with the paths of its folder and of the
    working directory made relative (a moved project is the same run), its
    segments, its input files' contents and its `context` (what else changes
    its later segments: the ranks, the LAMMPS version, the active window)."""
    deck = first_deck.replace(str(Path(workdir).resolve()), "<RUN>")
    if os.getcwd() != os.sep:
        deck = deck.replace(os.getcwd(), "<CWD>")
    digest = hashlib.sha256(deck.encode())
    digest.update(repr(ends).encode())
    digest.update(json.dumps(context, sort_keys=True, default=str).encode())
    for path in inputs:
        digest.update(Path(path).read_bytes())
    return digest.hexdigest()


def _say(message: str) -> None:
    # stderr is the rule's log under Snakemake
    print(f"checkpoint: {message}", file=sys.stderr)


def _marker(folder: Path, step: int) -> Path:
    return folder / f"step{step}.json"


def _markers(folder: Path) -> list[Path]:
    """The files of `folder` named as markers (`step{N}.json`)."""
    return sorted(p for p in Path(folder).glob("step*.json") if MARKER.fullmatch(p.name))


def read_marker(path: Path) -> dict | None:
    """A marker's content, None when the file is not a whole marker (empty,
    cut short, or not what `_commit` writes)."""
    try:
        marker = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    whole = (
        isinstance(marker, dict)
        and isinstance(marker.get("key"), str)
        and isinstance(marker.get("step"), int)
        and isinstance(marker.get("files"), dict)
        and f"step{marker['step']}.json" == Path(path).name
    )
    return marker if whole else None


def _file_record(path: Path) -> dict:
    return {"size": path.stat().st_size, "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}


def _damage(folder: Path, marker: dict) -> str:
    """What is wrong with the files a marker names (empty when nothing is)."""
    for name, recorded in marker["files"].items():
        path = folder / name
        if not path.is_file():
            return f"{name} is missing"
        size = path.stat().st_size
        if size != recorded.get("size"):
            return f"{name} holds {size} of its {recorded.get('size')} bytes"
        if _file_record(path)["sha256"] != recorded.get("sha256"):
            return f"{name} differs from what was written"
    return ""


def verify_restart(path: Path) -> None:
    """Refuse a restart file LAMMPS did not write: missing, empty, or not
    beginning with LAMMPS's restart header (the 2025.7.22 library reports no
    failed write_restart, so a full disk leaves such a file behind an exit 0)."""
    if not path.is_file() or path.stat().st_size == 0:
        raise RuntimeError(f"{path}: the restart file is missing or empty: not a checkpoint")
    with open(path, "rb") as f:
        if f.read(len(RESTART_MAGIC)) != RESTART_MAGIC:
            raise RuntimeError(f"{path}: not a LAMMPS restart file: not a checkpoint")


def _process_start(pid: int) -> str | None:
    """When process `pid` started (clock ticks since boot, /proc/PID/stat's
    22nd field), None if no such process: with the pid, it tells the
    process from a later one given the same pid."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return stat.rsplit(")", 1)[1].split()[19]


def _sign(folder: Path) -> None:
    """Mark `folder` as this project's, run by this process on this host."""
    owner = {
        "tag": OWNER_TAG,
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "pid_start": _process_start(os.getpid()),
        "started": time.time(),
    }
    tmp = folder / f"{OWNER}.tmp"
    tmp.write_text(json.dumps(owner))
    tmp.replace(folder / OWNER)


def owner_of(folder: Path) -> dict | None:
    """Who ran in a checkpoint folder; None when the project did not make it."""
    try:
        owner = json.loads((Path(folder) / OWNER).read_text())
    except (OSError, ValueError):
        return None
    return owner if isinstance(owner, dict) and owner.get("tag") == OWNER_TAG else None


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def segment_log(folder: Path, start: int) -> Path:
    """The LAMMPS log of the segment starting at step `start`."""
    return (folder / f"log.from{start}.lammps").resolve()


def _segment_start(path: Path) -> int:
    return int(path.name.removeprefix("log.from").removesuffix(".lammps"))


def join_segment_logs(folder: Path, log: Path) -> None:
    """The run's log: its segments' logs in order (written whole, by a rename)."""
    parts = sorted(folder.glob("log.from*.lammps"), key=_segment_start)
    tmp = log.with_name(log.name + ".tmp")
    tmp.write_text("".join(p.read_text(errors="replace") for p in parts))
    tmp.replace(log)


def checkpoint_restart(folder: Path, step: int) -> Path:
    """The restart file of step `step` (the rigid fix writes its `.rigid` beside)."""
    return (folder / f"step{step}.restart").resolve()


def resume_point(folder: Path, key: str) -> int | None:
    """The last step of this run (this key) whose checkpoint is whole (every
    file its marker names, of the size and content it had); None when none
    is, and then the files of every checkpoint in the folder go (another
    run's, or this run's damaged one: the run starts afresh). Says on stderr
    (the rule's log) each marker it passes over and why. It never deletes
    the folder."""
    folder = Path(folder)
    whole = []
    for path in _markers(folder):
        marker = read_marker(path)
        if marker is None:
            _say(f"{path}: not a whole marker (empty or corrupt): passed over")
        elif marker["key"] != key:
            _say(f"{path}: another run's checkpoint (its deck, inputs or context differ)")
        elif damage := _damage(folder, marker):
            _say(f"the checkpoint of step {marker['step']} is damaged ({damage}): passed over")
        else:
            whole.append(marker["step"])
    if whole:
        return max(whole)
    if folder.is_dir():
        for path in folder.glob("step*"):
            path.unlink()
        shutil.rmtree(folder / "frames", ignore_errors=True)
        if any(p.name != OWNER for p in folder.iterdir()):
            _say(f"{folder}: no whole checkpoint of this run: it starts afresh")
    return None


def run_in_segments(
    deck_of: Callable[[Segment], str],
    first: int,
    ends: list[int],
    workdir: Path,
    deck_name: str,
    log: Path,
    inputs: list[Path],
    ranks: int = 1,
    launcher: str = LOCAL_LAUNCHER,
    finished: Callable[[], bool] | None = None,
    after: Callable[[Segment], None] | None = None,
    context: dict | None = None,
) -> int | None:
    """Run from step `first` in segments ending at `ends` (the last is the
    run's end; `segment_ends`, module docstring); `deck_of(segment)` gives a
    segment's LAMMPS deck, to which this adds the writing of its checkpoint.
    A run that can end early (a bed settles) says so by `finished()` after a
    segment: the segments after it are not run. `after(segment)` runs after
    each segment, before its checkpoint is marked finished: what it writes
    in the folder as `step{end}.*` belongs to that checkpoint. `context` is
    what else, besides the first deck and the inputs, the run's later
    segments depend on (the active window's settings); the ranks and the
    LAMMPS version are added to it (`run_key`). Returns the step it resumed
    from, None for a run from its start. The checkpoint folder stays for the
    caller to collect per-segment files from (`discard_checkpoints`)."""
    workdir, log = Path(workdir), Path(log).resolve()
    folder = workdir / CHECKPOINT_DIR
    planned = segments(first, ends, folder)
    first_deck = deck_of(planned[0])
    context = {**(context or {}), "ranks": ranks, "lammps": lammps_version()}
    key = run_key(first_deck, inputs, [s.end for s in planned], workdir, context)
    resumed = resume_point(folder, key)
    start = first if resumed is None else resumed
    folder.mkdir(parents=True, exist_ok=True)
    _sign(folder)
    for part in folder.glob("log.from*.lammps"):
        if _segment_start(part) >= start:  # a killed segment's, run again below
            part.unlink()
    try:
        for segment in (s for s in planned if s.start >= start):
            restart = segment.restart
            text = first_deck if restart is None else deck_of(segment)
            deck = (
                workdir / deck_name
                if restart is None
                else folder / f"{deck_name}.from{segment.start}"
            )
            deck.write_text(segment_text(segment, text, folder))
            run_lammps(
                deck,
                segment_log(folder, segment.start),
                ranks=ranks,
                cwd=workdir,
                launcher=launcher,
            )
            if after is not None:
                after(segment)
            if finished is not None and finished():
                break
            if not segment.is_last:
                _commit(
                    folder, segment.end, key, previous=None if restart is None else segment.start
                )
    finally:
        # a failed segment's log too: LAMMPS's own message, in the rule's log
        join_segment_logs(folder, log)
    return resumed


def segments(first: int, ends: list[int], folder: Path) -> list[Segment]:
    """Every segment of a run from its start, each after the first from the
    checkpoint its predecessor writes in `folder`."""
    starts = [first, *ends[:-1]]
    return [
        Segment(first, s, e, ends[-1], None if s == first else checkpoint_restart(folder, s))
        for s, e in zip(starts, ends)
    ]


def segment_text(segment: Segment, deck: str, folder: Path) -> str:
    """A segment's deck as it runs: every segment but the last writes the
    checkpoint the next starts from."""
    text = deck
    if segment.restart is not None:
        text = f"# from the checkpoint of step {segment.start}\n" + deck
    if not segment.is_last:
        text += f"write_restart {checkpoint_restart(folder, segment.end)}\n"
    return text


def _commit(folder: Path, step: int, key: str, previous: int | None) -> None:
    """Mark the checkpoint of `step` finished: its restart file checked
    (`verify_restart`), its files on disk (fsync), then its marker, naming
    each file's size and digest, written whole and on disk; only then the one
    before it dropped (its marker first, then every `step{previous}.*` file)."""
    verify_restart(checkpoint_restart(folder, step))
    files = sorted(p for p in folder.glob(f"step{step}.*") if not MARKER.fullmatch(p.name))
    for path in files:
        _fsync(path)
    tmp = folder / "marker.tmp"
    tmp.write_text(
        json.dumps({"key": key, "step": step, "files": {p.name: _file_record(p) for p in files}})
    )
    _fsync(tmp)
    tmp.replace(_marker(folder, step))
    _fsync(folder)
    if previous is not None:
        _marker(folder, previous).unlink(missing_ok=True)
        for f in folder.glob(f"step{previous}.*"):
            f.unlink()


def discard_checkpoints(workdir: Path) -> None:
    shutil.rmtree(Path(workdir) / CHECKPOINT_DIR, ignore_errors=True)


@dataclass(frozen=True)
class Held:
    """A checkpoint folder of the project's under a results folder: its run,
    its size, the step its run would resume from (None: no segment
    finished), and why it must not go now ("" when it may)."""

    folder: Path
    size: int  # bytes
    resumable_from: int | None
    busy: str = ""

    @property
    def stale(self) -> bool:
        """Nothing to resume: no run, of any config, can use it."""
        return self.resumable_from is None


def _busy(folder: Path, owner: dict, now: float, grace: float) -> str:
    """Why a checkpoint folder may be in use: its run's process alive on
    this host, or, on another host (whose processes this one cannot see),
    touched within `grace` seconds; "" when neither."""
    if owner.get("host") == socket.gethostname():
        start = _process_start(int(owner.get("pid", -1)))
        if start is not None and start == owner.get("pid_start"):
            return f"its run is running (pid {owner['pid']})"
        return ""
    newest = max((p.stat().st_mtime for p in folder.rglob("*")), default=0.0)
    if now - newest < grace:
        return (
            f"its run on {owner.get('host')} wrote it {now - newest:.0f} s ago "
            f"(less than {grace:.0f} s)"
        )
    return ""


def held_checkpoints(results: Path, grace: float = GRACE_SECONDS) -> list[Held]:
    """Every checkpoint folder the project made under `results` (one with
    its OWNER file: a folder named `checkpoint` that is not is someone
    else's), by its run's folder."""
    held, now = [], time.time()
    for folder in sorted(p for p in Path(results).rglob(CHECKPOINT_DIR) if p.is_dir()):
        owner = owner_of(folder)
        if owner is None:
            continue
        steps = [m["step"] for m in map(read_marker, _markers(folder)) if m is not None]
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        busy = _busy(folder, owner, now, grace)
        held.append(Held(folder, size, max(steps) if steps else None, busy))
    return held


def outside(held: list[Held], live: list[Path]) -> list[Held]:
    """The checkpoints of runs outside every `live` folder (a run a config
    makes, or a study's folder of them)."""
    live = {Path(f).resolve() for f in live}
    return [
        h
        for h in held
        if not any(f == h.folder.parent.resolve() or f in h.folder.resolve().parents for f in live)
    ]


def snakemake_running(project: Path) -> bool:
    """A Snakemake holds the project's lock (.snakemake/locks): its jobs may
    be writing checkpoints this host's processes cannot show (on a cluster)."""
    locks = Path(project) / ".snakemake" / "locks"
    return locks.is_dir() and any(locks.iterdir())


def remove_checkpoints(
    held: list[Held], named: list[Path], locked: bool = False
) -> tuple[list[Held], list[tuple[Held, str]]]:
    """Remove the stale checkpoints and those whose run's folder (or the
    checkpoint folder itself) is `named`, unless busy (its run running, or
    `locked`: a Snakemake holds the project's lock); keep any other. Returns
    (removed, kept with why)."""
    named = {Path(n).resolve() for n in named}
    removed, kept = [], []
    for h in held:
        asked = h.stale or {h.folder.resolve(), h.folder.parent.resolve()} & named
        if not asked:
            kept.append((h, f"its run resumes from step {h.resumable_from}; name its folder to remove it"))
        elif h.busy:
            kept.append((h, h.busy))
        elif locked:
            kept.append((h, "a Snakemake holds this project's lock (.snakemake/locks)"))
        else:
            shutil.rmtree(h.folder, ignore_errors=True)
            removed.append(h)
    return removed, kept
