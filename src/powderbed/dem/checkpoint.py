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


def run_key(first_deck: str, inputs: list[Path], ends: list[int], workdir: Path) -> str:
    """The run's identity: its deck, with the paths of its folder and of the
    working directory made relative (a moved project is the same run), its
    segments and its input files' contents."""
    deck = first_deck.replace(str(Path(workdir).resolve()), "<RUN>")
    if os.getcwd() != os.sep:
        deck = deck.replace(os.getcwd(), "<CWD>")
    digest = hashlib.sha256(deck.encode())
    digest.update(repr(ends).encode())
    for path in inputs:
        digest.update(Path(path).read_bytes())
    return digest.hexdigest()


def _marker(folder: Path, step: int) -> Path:
    return folder / f"step{step}.json"


def _marker_step(marker: Path) -> int:
    return int(marker.stem.removeprefix("step"))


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
    """The last step of this run (this key) with a finished checkpoint; with
    none, the folder (another run's checkpoints, or none finished) is deleted."""
    steps = []
    for marker in folder.glob("step*.json"):
        try:
            if json.loads(marker.read_text())["key"] == key:
                steps.append(_marker_step(marker))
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
    after: Callable[[Segment], None] | None = None,
) -> int | None:
    """Run from step `first` in segments ending at `ends` (the last is the
    run's end; `segment_ends`, module docstring); `deck_of(segment)` gives a
    segment's LAMMPS deck, to which this adds the writing of its checkpoint.
    A run that can end early (a bed settles) says so by `finished()` after a
    segment: the segments after it are not run. `after(segment)` runs after
    each segment, before its checkpoint is marked finished: what it writes
    in the folder as `step{end}.*` belongs to that checkpoint. Returns the step it resumed
    from, None for a run from its start. The checkpoint folder stays for the
    caller to collect per-segment files from (`discard_checkpoints`)."""
    workdir, log = Path(workdir), Path(log).resolve()
    folder = workdir / CHECKPOINT_DIR
    planned = segments(first, ends, folder)
    first_deck = deck_of(planned[0])
    key = run_key(first_deck, inputs, [s.end for s in planned], workdir)
    resumed = resume_point(folder, key)
    start = first if resumed is None else resumed
    folder.mkdir(parents=True, exist_ok=True)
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
    """Mark the checkpoint of `step` finished, then drop the one before it
    (its marker first, then every `step{previous}.*` file)."""
    tmp = folder / "marker.tmp"
    tmp.write_text(json.dumps({"key": key, "step": step}))
    tmp.replace(_marker(folder, step))
    if previous is not None:
        _marker(folder, previous).unlink(missing_ok=True)
        for f in folder.glob(f"step{previous}.*"):
            f.unlink()


def discard_checkpoints(workdir: Path) -> None:
    shutil.rmtree(Path(workdir) / CHECKPOINT_DIR, ignore_errors=True)


@dataclass(frozen=True)
class Held:
    """A checkpoint folder under a results folder: its run, its size and the
    step its run would resume from (None: no segment finished)."""

    folder: Path
    size: int  # bytes
    resumable_from: int | None

    @property
    def stale(self) -> bool:
        """Nothing to resume: no run, of any config, can use it."""
        return self.resumable_from is None


def held_checkpoints(results: Path) -> list[Held]:
    """Every checkpoint folder under `results`, by its run's folder."""
    held = []
    for folder in sorted(p for p in Path(results).rglob(CHECKPOINT_DIR) if p.is_dir()):
        steps = [_marker_step(m) for m in folder.glob("step*.json")]
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        held.append(Held(folder, size, max(steps) if steps else None))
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


def remove_checkpoints(held: list[Held], named: list[Path]) -> tuple[list[Held], list[Held]]:
    """Remove the stale checkpoints and those whose run's folder (or the
    checkpoint folder itself) is `named`; keep any other that a run could
    resume. Returns (removed, kept)."""
    named = {Path(n).resolve() for n in named}
    removed, kept = [], []
    for h in held:
        if h.stale or {h.folder.resolve(), h.folder.parent.resolve()} & named:
            shutil.rmtree(h.folder, ignore_errors=True)
            removed.append(h)
        else:
            kept.append(h)
    return removed, kept
