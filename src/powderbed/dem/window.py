"""The active window of a spreading run: bodies at rest leave the integration.

A long bed is mostly at rest (the bed far ahead of the heap, the settled layer
far behind the spreader), yet every body is integrated at every step. With the
window (config `active_window`) the run is cut into segments `interval`
apart, and at each cut (a regroup) the bodies are split in two groups:

- frozen: at rest (every sphere slower than `rest_speed`, and none moved
  farther than `rest_speed` times the time since the last regroup) for at
  least `rest_time`, farther than `margin` from every moving body, and outside
  the spreader's zone (the spreader, and ahead of its front the distance it
  travels in one interval plus `ahead`, the measured reach of its push);
- active: the rest, integrated by the rigid fix as without the window.

Frozen bodies are exactly still: they are left out of the rigid fix's group
(not integrated, no gravity), their spheres' velocities and spins are zero,
and `neigh_modify exclude group frozen frozen` drops the pairs between them,
as LAMMPS's chute benchmark builds its frozen rough base. A frozen body thaws
at the next regroup that finds a moving body within the margin, or the
spreader's zone reaching it; the margin must cover what moves in one interval.

What a thaw loses: the contact history (tangential and rolling springs) of
the pairs between two frozen bodies, which the exclusion drops; a pair between
a frozen and an active body keeps its history, and so does every floor contact.

The regroup is Python between two LAMMPS processes, as the checkpointed
segments already are (`powderbed.dem.checkpoint`): each segment's deck names
its frozen bodies and gives the rigid fix the mass properties of its active
ones; at its end LAMMPS writes the spheres' state and the contact forces,
from which the next segment's groups are chosen. Every such state is a
checkpoint's, so a killed run resumes with the groups it would have had.

Counted in every run (`frozen_hits`, `frozen_fraction`): at each regroup, the
contacts between a frozen body and a moving one (or the blade) that carry more
than `hit_weights` times the frozen body's weight. A frozen body cannot
yield, so a non-zero count means the margins let something reach one.
"""

import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

from powderbed.dem.dump import read_snapshot
from powderbed.dem.summaries import base_type

# LAMMPS groups of the bed's bodies under the window
FROZEN = "frozen"
ACTIVE = "active"


@dataclass(frozen=True)
class ActiveWindow:
    """The window's settings (config `active_window`, lengths in m)."""

    rest_speed: float  # m/s
    rest_time: float  # s
    margin: float  # m
    ahead: float  # m, beyond the spreader's front and one interval's travel
    interval: float  # s between regroups
    hit_weights: float  # a hit's force, in weights of the frozen body
    # the run may end (`early_end`) once the bodies of its measurement box
    # (`box_y`, m; None: not given) are frozen and the spreader's rear is
    # `early_end_margin` (m) past it; a run given the box records where it
    # could have ended either way (`WindowState.early_end_steps`)
    early_end: bool = False
    early_end_margin: float = 0.0
    box_y: tuple[float, float] | None = None

    @classmethod
    def from_config(cls, section: dict | None, diameter: float) -> "ActiveWindow | None":
        """The window of config section `active_window`; None when it is off."""
        if not section or not section.get("enabled", False):
            return None
        return cls(
            rest_speed=section["rest_speed"],
            rest_time=section["rest_time"],
            margin=section["margin"] * diameter,
            ahead=section["ahead"] * diameter,
            interval=section["interval"],
            hit_weights=section["hit_weights"],
            early_end=section["early_end"],
            early_end_margin=section["early_end_margin"] * diameter,
            # the rules give the box (analysis.box.y, [D]) only to a run that may end early
            box_y=tuple(y * diameter for y in section["box_y"]) if "box_y" in section else None,
        )

    def interval_steps(self, timestep: float) -> int:
        return max(1, int(round(self.interval / timestep)))


@dataclass
class WindowState:
    """What a regroup leaves for the next segment (a checkpoint holds it)."""

    step: int
    frozen: list[int]  # bodies (molecule IDs) frozen in the next segment
    rest: dict[int, float] = field(default_factory=dict)  # s each body has been at rest
    hits: int = 0  # frozen_hits so far
    hit_details: list[dict] = field(default_factory=list)  # each hit (count_hits), with its step
    frozen_sphere_steps: float = 0.0  # sum over segments of frozen spheres x steps
    sphere_steps: float = 0.0  # ... of all spheres x steps
    shares: list[list[float]] = field(default_factory=list)  # [step, frozen share] per segment
    regroup_seconds: float = 0.0  # Python time spent choosing the groups
    # the regroups after which the run could end early: every body reaching
    # into the measurement box frozen, the spreader's rear the margin past it
    early_end_steps: list[int] = field(default_factory=list)

    def write(self, path: Path) -> None:
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(asdict(self)))
        tmp.replace(path)

    @classmethod
    def read(cls, path: Path) -> "WindowState":
        values = json.loads(Path(path).read_text())
        values["rest"] = {int(k): v for k, v in values["rest"].items()}
        return cls(**values)

    @property
    def frozen_fraction(self) -> float:
        """The mean share of the bed's spheres frozen, over the steps run."""
        return self.frozen_sphere_steps / self.sphere_steps if self.sphere_steps else 0.0


# the files of a regroup at `step` in a run's checkpoint folder: the spheres'
# state and contact forces LAMMPS wrote, every body's rigid-fix line, the
# rigid fix's input of the next segment (its active bodies), the state above
# (not `.json`: a checkpoint's markers are its `step*.json`)
def state_dump(folder: Path, step: int) -> Path:
    return folder / f"step{step}.state"


def bodies_file(folder: Path, step: int) -> Path:
    return folder / f"step{step}.bodies.rigid"


def active_file(folder: Path, step: int) -> Path:
    return folder / f"step{step}.active.rigid"


def window_file(folder: Path, step: int) -> Path:
    return folder / f"step{step}.window"


def end_commands(folder: Path, step: int) -> list[str]:
    """After a segment's run: every sphere's state (the spreader's too), for
    the regroup. (The contacts are found from the spheres' overlaps: LAMMPS's
    local computes would change the run's digits.)"""
    return [
        f"write_dump all custom {state_dump(folder, step)} id mol type x y z vx vy vz radius "
        'modify format float "%.15g"',
    ]


def freeze_commands(frozen: list[int], particles: str) -> list[str]:
    """A segment's groups: `frozen` still and out of the integration, the
    rest of `particles` in ACTIVE (the rigid fix's group)."""
    # a restart keeps the groups of the segment before, and a group command
    # adds to a group: each is emptied first (`empty` makes it if it is new)
    renewed = [f"group {g} {word}" for g in (FROZEN, ACTIVE) for word in ("empty", "clear")]
    return [
        *renewed,
        f"group {FROZEN} molecule {id_ranges(frozen)}",
        f"group {ACTIVE} subtract {particles} {FROZEN}",
        f"velocity {FROZEN} set 0.0 0.0 0.0 units box",
        f"set group {FROZEN} omega 0.0 0.0 0.0",
        f"neigh_modify exclude group {FROZEN} {FROZEN}",
    ]


def id_ranges(ids: list[int]) -> str:
    """IDs as LAMMPS's group command takes them, runs written A:B."""
    ids = sorted(ids)
    words, k = [], 0
    while k < len(ids):
        j = k
        while j + 1 < len(ids) and ids[j + 1] == ids[j] + 1:
            j += 1
        words.append(f"{ids[k]}:{ids[j]}" if j > k else f"{ids[k]}")
        k = j + 1
    return " ".join(words)


def read_bodies(path: Path) -> dict[int, str]:
    """A rigid fix's file (`infile`, `.rigid`) as its lines by body ID."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and ln[0] != "#"]
    return {int(ln.split()[0]): ln for ln in lines[1:]}


def write_bodies(path: Path, bodies: dict[int, str]) -> None:
    lines = [f"# powderbed active window: {len(bodies)} bodies", str(len(bodies))]
    path.write_text("\n".join([*lines, *(bodies[b] for b in sorted(bodies))]) + "\n")


def stilled(line: str) -> str:
    """A body's rigid-fix line with its velocity and angular momentum zero."""
    words = line.split()
    words[11:17] = ["0"] * 6
    return " ".join(words)


def body_masses(bodies: dict[int, str]) -> pd.Series:
    return pd.Series({b: float(line.split()[1]) for b, line in bodies.items()})


@dataclass(frozen=True)
class Zone:
    """Where, along y, the spreader reaches in the next interval (m)."""

    back: float
    front: float


def body_motion(atoms: pd.DataFrame, before: pd.DataFrame, width: float) -> pd.DataFrame:
    """Each body's fastest sphere (m/s) and farthest move (m) since `before`
    (the same spheres, by `id`, at the last regroup; x periodic over `width`)."""
    speed = np.sqrt(atoms["vx"] ** 2 + atoms["vy"] ** 2 + atoms["vz"] ** 2)
    then = before.set_index("id").loc[atoms["id"], ["x", "y", "z"]].to_numpy()
    d = atoms[["x", "y", "z"]].to_numpy() - then
    d[:, 0] -= width * np.round(d[:, 0] / width)
    moved = np.linalg.norm(d, axis=1)
    frame = pd.DataFrame({"mol": atoms["mol"], "speed": speed, "moved": moved})
    return frame.groupby("mol").max()


def near_moving(
    atoms: pd.DataFrame,
    moving: pd.Index,
    margin: float,
    box: np.ndarray,
    candidates: list[int] | None = None,
) -> set[int]:
    """Of the `candidates` bodies (all, if None), those with a sphere within
    `margin` (surface to surface) of a sphere of a `moving` body; x is
    periodic over `box`."""
    mol, radius = atoms["mol"].to_numpy().astype(int), atoms["radius"].to_numpy()
    mask = np.isin(mol, np.asarray(moving, dtype=int))
    # only the candidates' pairs are searched: at a regroup, few bodies are
    # candidates, and moving x everyone costs most of the regroup
    asked = np.ones(len(atoms), bool) if candidates is None else np.isin(mol, candidates)
    if not mask.any() or not asked.any():
        return set()
    # centres within margin + r_i + r_j (bounded by the largest radius), then exact
    i, j, distance = _pairs_within(atoms, mask, asked, margin + 2 * radius.max(), box)
    close = distance - radius[i] - radius[j] <= margin
    return set(mol[j[close]].tolist())


def _pairs_within(
    atoms: pd.DataFrame, first: np.ndarray, second: np.ndarray, reach: float, box: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sphere pairs (i of `first`, j of `second`, indices into `atoms`) whose
    centres lie within `reach`, and their distances; x periodic over `box`."""
    xyz = atoms[["x", "y", "z"]].to_numpy() - box[:, 0] + np.array([0.0, 1.0, 1.0])
    width = box[0, 1] - box[0, 0]
    xyz[:, 0] = np.mod(xyz[:, 0], width)
    size = [width, 1e9, 1e9]  # periodic in x only: the others far beyond the bed
    a, b = np.flatnonzero(first), np.flatnonzero(second)
    pairs = cKDTree(xyz[a], boxsize=size).sparse_distance_matrix(
        cKDTree(xyz[b], boxsize=size), reach, output_type="ndarray"
    )
    return a[pairs["i"]], b[pairs["j"]], pairs["v"]


def in_zone(atoms: pd.DataFrame, zone: Zone, margin: float) -> set[int]:
    """The bodies with a sphere within `margin` of the spreader's zone along y."""
    y, r = atoms["y"], atoms["radius"]
    reach = (y + r > zone.back - margin) & (y - r < zone.front + margin)
    return set(atoms.loc[reach, "mol"].astype(int).tolist())


def choose_frozen(
    atoms: pd.DataFrame,
    before: pd.DataFrame,
    rest: dict[int, float],
    elapsed: float,
    window: ActiveWindow,
    zone: Zone,
    box: np.ndarray,
) -> tuple[list[int], dict[int, float], pd.Index]:
    """The freeze/thaw rule at a regroup, `elapsed` s after the last (whose
    spheres were `before`). Returns the bodies frozen next, each body's time
    at rest, and the moving bodies."""
    motion = body_motion(atoms, before, box[0, 1] - box[0, 0])
    resting = (motion["speed"] < window.rest_speed) & (
        motion["moved"] < window.rest_speed * elapsed
    )
    rest_now = {
        int(b): (rest.get(int(b), 0.0) + elapsed if still else 0.0) for b, still in resting.items()
    }
    moving = motion.index[~resting]
    in_reach = in_zone(atoms, zone, window.margin)
    rested = [b for b, t in rest_now.items() if t >= window.rest_time - 1e-12 and b not in in_reach]
    near = near_moving(atoms, moving, window.margin, box, candidates=rested)
    return [b for b in sorted(rested) if b not in near], rest_now, moving


def count_hits(
    atoms: pd.DataFrame,
    frozen: list[int],
    moving: pd.Index,
    masses: pd.Series,
    k_n: float,
    window: ActiveWindow,
    gravity: float,
    box: np.ndarray,
) -> list[dict]:
    """Contacts of a frozen body with a moving body or the spreader (its
    spheres given molecule 0) whose normal force k_n * overlap (the
    Hookean contact's) exceeds `hit_weights` of the frozen body's weight:
    one per (frozen body, other body) pair, with the largest force (in the
    frozen body's weights), the other sphere's speed (m/s) and where (y, m)."""
    mol = atoms["mol"].to_numpy().astype(int)
    mine = np.isin(mol, frozen)
    others = np.isin(mol, np.asarray(moving, dtype=int)) | (mol == 0)
    if not mine.any() or not others.any():
        return []
    radius = atoms["radius"].to_numpy()
    i, j, distance = _pairs_within(atoms, mine, others, 2 * radius.max(), box)
    weights = k_n * (radius[i] + radius[j] - distance) / (masses[mol[i]].to_numpy() * gravity)
    speed = np.linalg.norm(atoms[["vx", "vy", "vz"]].to_numpy()[j], axis=1)
    hits: dict[tuple[int, int], dict] = {}
    for k in np.flatnonzero(weights > window.hit_weights):
        pair = (int(mol[i[k]]), int(mol[j[k]]))
        if pair not in hits or weights[k] > hits[pair]["weights"]:
            hits[pair] = {
                "frozen": pair[0],
                "other": pair[1],
                "weights": float(weights[k]),
                "speed": float(speed[k]),
                "y": float(atoms["y"].iat[i[k]]),
            }
    return list(hits.values())


def regroup(
    folder: Path,
    start: int,
    end: int,
    window: ActiveWindow,
    timestep: float,
    zone: Zone,
    first_bodies: Path,
    first_spheres: Path,
    gravity: float,
    k_n: float,
    n_types: int,
) -> WindowState:
    """The regroup at the end (`end`) of the segment from `start`: read what
    LAMMPS wrote, count the hits, choose the next segment's frozen bodies and
    write their files (bodies_file, active_file, window_file). The run's
    first segment starts from `first_bodies` (the bed's rigid-fix file) and
    `first_spheres` (its dump)."""
    clock = time.perf_counter()
    before = (
        WindowState.read(window_file(folder, start))
        if window_file(folder, start).exists()
        else WindowState(step=start, frozen=[])
    )
    previous = (
        read_bodies(bodies_file(folder, start))
        if bodies_file(folder, start).exists()
        else read_bodies(first_bodies)
    )
    every, box = read_snapshot(state_dump(folder, end))
    # the rough base never moves: it is neither a body nor a mover to keep clear of
    every = every[every["type"] != base_type(n_types)].copy()
    # the bed's spheres are its `n_types` types; the spreader's, molecule 0 here
    every.loc[every["type"] > n_types, "mol"] = 0
    atoms = every[every["mol"] > 0]
    start_spheres = state_dump(folder, start)
    spheres_before, _ = read_snapshot(start_spheres if start_spheres.exists() else first_spheres)
    spheres_before = spheres_before[spheres_before["type"] <= n_types]
    # the bodies integrated in the segment have new lines; the frozen keep theirs
    bodies = {**previous}
    if (folder / f"step{end}.restart.rigid").exists():
        bodies.update(read_bodies(folder / f"step{end}.restart.rigid"))
    elapsed = (end - start) * timestep
    frozen, rest, moving = choose_frozen(
        atoms, spheres_before, before.rest, elapsed, window, zone, box
    )
    hits = count_hits(every, before.frozen, moving, body_masses(bodies), k_n, window, gravity, box)
    hits = [{"step": end, **hit} for hit in hits]
    for b in frozen:
        bodies[b] = stilled(bodies[b])
    write_bodies(bodies_file(folder, end), bodies)
    frozen_set = set(frozen)
    write_bodies(
        active_file(folder, end), {b: ln for b, ln in bodies.items() if b not in frozen_set}
    )
    spheres = len(atoms)
    frozen_spheres = int(atoms["mol"].isin(before.frozen).sum())
    state = WindowState(
        step=end,
        frozen=frozen,
        rest=rest,
        hits=before.hits + len(hits),
        hit_details=before.hit_details + hits,
        frozen_sphere_steps=before.frozen_sphere_steps + frozen_spheres * (end - start),
        sphere_steps=before.sphere_steps + spheres * (end - start),
        shares=[*before.shares, [start, frozen_spheres / spheres]],
        regroup_seconds=before.regroup_seconds + time.perf_counter() - clock,
        early_end_steps=before.early_end_steps
        + ([end] if _could_end(atoms, frozen_set, window, zone) else []),
    )
    state.write(window_file(folder, end))
    return state


def _could_end(atoms: pd.DataFrame, frozen: set[int], window: ActiveWindow, zone: Zone) -> bool:
    """Whether the spreader's rear (the zone's back) is the early end's margin
    past the measurement box and every body reaching into the box is `frozen`."""
    box = window.box_y
    if box is None or zone.back < box[1] + window.early_end_margin:
        return False
    y, r = atoms["y"], atoms["radius"]
    inside = atoms.loc[(y + r > box[0]) & (y - r < box[1]), "mol"].astype(int)
    return set(inside.tolist()) <= frozen
