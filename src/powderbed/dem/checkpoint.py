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
declared outputs: Snakemake deletes the outputs of a killed job before it
reruns it, never this folder. Each finished segment leaves a marker naming
the run's key (a hash of its first deck and its input files), so a run whose
parameters or input changed never resumes from another run's checkpoint.
"""

import hashlib
import json
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from powderbed.dem.engine import LOCAL_LAUNCHER, run_lammps

CHECKPOINT_DIR = "checkpoint"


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


def run_key(first_deck: str, inputs: list[Path], ends: list[int]) -> str:
    digest = hashlib.sha256(first_deck.encode())
    digest.update(repr(ends).encode())
    for path in inputs:
        digest.update(Path(path).read_bytes())
    return digest.hexdigest()


def _marker(folder: Path, step: int) -> Path:
    return folder / f"step{step}.json"


def checkpoint_restart(folder: Path, step: int) -> Path:
    """The restart file of step `step` (the rigid fix writes its `.rigid` beside)."""
    return (folder / f"step{step}.restart").resolve()


def resume_point(folder: Path, key: str) -> int | None:
    """The last step of this run (this key) with a finished checkpoint; with
    none, the folder (another run's checkpoints, or none finished) is deleted."""
    steps = []
    for marker in folder.glob("step*.json"):
        try:
            if json.loads(marker.read_text())["key"] == key:
                steps.append(int(marker.stem.removeprefix("step")))
        except (ValueError, KeyError):
            continue  # not a marker (they are written whole, by a rename)
    if not steps:
        shutil.rmtree(folder, ignore_errors=True)
        return None
    return max(steps)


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
) -> int | None:
    """Run from step `first` in segments ending at `ends` (the last is the
    run's end; `segment_ends`, module docstring); `deck_of(segment)` gives a
    segment's LAMMPS deck, to which this adds the writing of its checkpoint.
    A run that can end early (a bed settles) says so by `finished()` after a
    segment: the segments after it are not run. Returns the step it resumed
    from, None for a run from its start. The checkpoint folder stays for the
    caller to collect per-segment files from (`discard_checkpoints`)."""
    workdir, log = Path(workdir), Path(log).resolve()
    folder = workdir / CHECKPOINT_DIR
    planned = segments(first, ends, folder)
    first_deck = deck_of(planned[0])
    key = run_key(first_deck, inputs, [s.end for s in planned])
    resumed = resume_point(folder, key)
    start = first if resumed is None else resumed
    folder.mkdir(parents=True, exist_ok=True)
    for segment in (s for s in planned if s.start >= start):
        restart = segment.restart
        text = first_deck if restart is None else deck_of(segment)
        deck = (
            workdir / deck_name if restart is None else folder / f"{deck_name}.from{segment.start}"
        )
        deck.write_text(segment_text(segment, text, folder, log))
        run_lammps(
            deck,
            log,
            ranks=ranks,
            cwd=workdir,
            launcher=launcher,
            append_log=restart is not None,
        )
        if finished is not None and finished():
            break
        if not segment.is_last:
            _commit(folder, segment.end, key, previous=None if restart is None else segment.start)
    return resumed


def segments(first: int, ends: list[int], folder: Path) -> list[Segment]:
    """Every segment of a run from its start, each after the first from the
    checkpoint its predecessor writes in `folder`."""
    starts = [first, *ends[:-1]]
    return [
        Segment(first, s, e, ends[-1], None if s == first else checkpoint_restart(folder, s))
        for s, e in zip(starts, ends)
    ]


def segment_text(segment: Segment, deck: str, folder: Path, log: Path) -> str:
    """A segment's deck as it runs: a later segment adds to the run's log,
    which LAMMPS then opens itself (the command line opens none); every
    segment but the last writes the checkpoint the next starts from."""
    text = deck
    if segment.restart is not None:
        text = f"log {log} append\n# from the checkpoint of step {segment.start}\n" + deck
    if not segment.is_last:
        text += f"write_restart {checkpoint_restart(folder, segment.end)}\n"
    return text


def _commit(folder: Path, step: int, key: str, previous: int | None) -> None:
    """Mark the checkpoint of `step` finished, then drop the one before it."""
    tmp = folder / "marker.tmp"
    tmp.write_text(json.dumps({"key": key, "step": step}))
    tmp.replace(_marker(folder, step))
    if previous is not None:
        _marker(folder, previous).unlink(missing_ok=True)
        for f in folder.glob(f"{checkpoint_restart(folder, previous).name}*"):
            f.unlink()


def discard_checkpoints(workdir: Path) -> None:
    shutil.rmtree(Path(workdir) / CHECKPOINT_DIR, ignore_errors=True)


def stale_checkpoints(results: Path, live: list[Path]) -> list[Path]:
    """The checkpoint folders under `results` that no run of the config can
    resume: those outside every `live` folder (a run the config makes, or a
    study's folder of them). A changed parameter that names a run's folder
    leaves the old folder's checkpoint behind, which no job would ever
    visit again; a run the config still makes keeps its checkpoint, killed
    or not, whatever this invocation's targets."""
    live = {Path(f).resolve() for f in live}
    found = sorted(p for p in Path(results).rglob(CHECKPOINT_DIR) if p.is_dir())
    return [
        p
        for p in found
        if not any(f == p.parent.resolve() or f in p.resolve().parents for f in live)
    ]


def remove_stale_checkpoints(results: Path, live: list[Path]) -> list[tuple[Path, int]]:
    """Delete `stale_checkpoints`; returns each folder and the bytes it held."""
    removed = []
    for folder in stale_checkpoints(results, live):
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        shutil.rmtree(folder, ignore_errors=True)
        removed.append((folder, size))
    return removed
