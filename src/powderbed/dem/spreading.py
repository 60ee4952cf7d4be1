"""A spreading run: a spreader crosses a settled bed at its speed (Section
2.2, Fig. 2b), continuing the bed's restart in checkpointed segments.

What a spreader is to a run is the `Spreader` interface; the kinds live in
`powderbed.spreaders` (the super-ellipse blade, the roller). Adding one is a
subclass there, its config section and its rule (docs/extending.md).
"""

from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.base import BASE, base_commands
from powderbed.dem.checkpoint import (
    CHECKPOINT_DIR,
    Segment,
    discard_checkpoints,
    run_in_segments,
    segment_ends,
)
from powderbed.dem.dump import read_dump
from powderbed.dem.engine import LAMMPS_LOG, loop_stats
from powderbed.dem.guard import Guard, collision_steps, fall_speed
from powderbed.dem.scene import (
    PARTICLES,
    Scene,
    body_energy_commands,
    common_commands,
    dump_command,
    fmt,
    gravity_commands,
)
from powderbed.dem.summaries import BED_DUMP, BED_RESTART, BED_SUMMARY, BedSummary, RunSummary
from powderbed.dem.window import (
    ACTIVE,
    ActiveWindow,
    WindowState,
    Zone,
    active_file,
    end_commands,
    freeze_commands,
    regroup,
    window_file,
)


@dataclass(frozen=True)
class Pass:
    """Where a spreader starts and ends over a bed (config `spreading`, m)."""

    start_clearance: float  # the front edge starts this far behind the bed's rear slope
    end: float  # the last point touching the layer ends here (bed end + travel beyond it)
    # s: then the spreader stands still this long. The layer it has just left
    # is still moving when it stops (the box's far end was spread a few ms
    # before): measured as docs/model.md says
    settle: float
    dam_height: float = 0.0  # a wall across the bed's far end up to this height (0: none)

    @classmethod
    def from_config(cls, spreading: dict, domain: dict, diameter: float) -> "Pass":
        return cls(
            start_clearance=spreading["start_clearance"] * diameter,
            end=(domain["bed_length"] + spreading["travel_beyond_bed"]) * diameter,
            settle=spreading["settle_time"],
            dam_height=spreading["dam_height"] * diameter,
        )


class Spreader(ABC):
    """A spreader as a spreading run sees it. It translates along +y at
    `velocity` with its lowest point `gap` above the wall."""

    kind: str  # the run's `spreader` column: "blade", "roller"
    velocity: float  # m/s
    gap: float  # m

    @property
    @abstractmethod
    def ahead(self) -> float:
        """How far (m) its front edge lies ahead of its lowest point."""

    @property
    @abstractmethod
    def behind(self) -> float:
        """How far (m) behind its lowest point it last touches the layer."""

    @abstractmethod
    def fastest_motion(self) -> tuple[float, str]:
        """The fastest speed (m/s) it drives, which the blow-up guard bounds, and what moves so."""

    @abstractmethod
    def commands(
        self, scene: Scene, start_y: float, bed: BedSummary, first_segment: bool
    ) -> list[str]:
        """Its LAMMPS commands, its lowest point starting at y = `start_y`;
        the first segment creates what a checkpoint then holds. They include
        the neighbour exclusions of the particles' own bodies (PARTICLES)."""

    @abstractmethod
    def hold_commands(
        self, scene: Scene, start_y: float, held_y: float, bed: BedSummary
    ) -> list[str]:
        """Its LAMMPS commands while it stands still after its pass, its
        lowest point at y = `held_y` (it started at `start_y`); a segment of
        the settle always starts from a checkpoint, which holds its atoms."""

    @abstractmethod
    def run_name(self) -> str:
        """Its run's folder under `results/spreading/{mix}/seed{seed}/`, as its rule names it."""

    @abstractmethod
    def fields(self) -> dict:
        """Its parameters, as the run's summary records them (`spreader` first)."""

    def ghost_reach(self, particle_diameter: float) -> float:
        """The ghost cutoff (m) its own atoms need; 0 for a wall without atoms."""
        return 0.0

    def atom_count(self) -> int:
        """Atoms it adds to a run."""
        return 0

    def prepare(self, workdir: Path, start_y: float, scene: Scene, bed: BedSummary) -> list[Path]:
        """Write the files its commands read; returns them (a checkpoint's key covers them)."""
        return []

    def thermo_columns(self) -> list[str]:
        """Thermo columns it adds, to check its motion against."""
        return []

    def measured(self, log: Path, hold_from: int) -> dict:
        """What LAMMPS measured of it in the run's log (from step `hold_from`
        on, it is held still)."""
        return {}

    def start_y(self, bed_rear: float, travel: Pass) -> float:
        """Where its lowest point starts: the front edge `start_clearance`
        behind the rearmost bed sphere reaching above the gap."""
        return bed_rear - travel.start_clearance - self.ahead

    def end_y(self, travel: Pass) -> float:
        return travel.end + self.behind


def bed_rear(bed_dump: Path | str, gap: float) -> float:
    """The rearmost y of the bed's spheres reaching above `gap` (the poured
    bed's ends slope); 0 when none does."""
    spheres = read_dump(bed_dump).spheres
    tall = spheres[spheres["z"] + spheres["radius"] > gap]
    return float((tall["y"] - tall["radius"]).min()) if len(tall) else 0.0


@dataclass(frozen=True)
class BedInput:
    """A settled bed a run continues: its folder (`rainfall_bed`'s) and summary."""

    folder: Path
    summary: BedSummary

    @classmethod
    def in_folder(cls, folder: Path | str) -> "BedInput":
        return cls(Path(folder), BedSummary.read(Path(folder) / BED_SUMMARY))

    @property
    def restart(self) -> Path:
        return self.folder / BED_RESTART


# the group of the particles and the rough base, the bed a run dumps
BED = "bed"
# a spreading run's files in its folder, beside its deck and LAMMPS's log
FINAL_DUMP = "final.dump"
RUN_SUMMARY = "run.json"
# the dumps along the way (`run.snapshots`): FRAMES/frame.{step}.dump. They
# are written in the checkpoint folder, which survives a killed job (Snakemake
# deletes a directory output before it reruns the job), and moved to FRAMES
# when the run ends.
FRAMES = "frames"
# with the active window: its last regroup's state (hits, the frozen share of
# each segment, the regroups' time), beside the summary
WINDOW_SUMMARY = "window.json"


@dataclass(frozen=True)
class SpreadPlan:
    """A spreading run ready to go: the spreader placed over the bed (None:
    the bare run), how long it travels, the guard, and each segment's deck."""

    scene: Scene
    spreader: Spreader | None
    bed: BedSummary
    restart: Path  # the bed's
    start_y: float  # m, the spreader's lowest point at the start
    duration: float  # s of the pass
    settle: float  # s the spreader then stands still
    timestep: float  # s, the scene's fraction of the bed's collision time
    comm_cutoff: float  # m
    guard: Guard
    inputs: list[Path]  # files the first deck reads (a checkpoint's key)
    window: ActiveWindow | None = None  # bodies at rest leave the integration (None: off)
    dam_height: float = 0.0  # m, the wall across the bed's far end (0: none)

    @property
    def first(self) -> int:
        """The step the bed's restart holds."""
        return self.bed.restart_step

    @property
    def pass_end(self) -> int:
        """The step the spreader stops at."""
        return self.first + int(np.ceil(self.duration / self.timestep))

    @property
    def last(self) -> int:
        return self.pass_end + int(np.ceil(self.settle / self.timestep))

    @property
    def held_y(self) -> float:
        """Where the spreader's lowest point stands during the settle."""
        assert self.spreader is not None
        return self.start_y + self.spreader.velocity * (self.pass_end - self.first) * self.timestep

    def spreader_y(self, step: int) -> float:
        """Where the spreader's lowest point is at `step`."""
        assert self.spreader is not None
        moved = min(step, self.pass_end) - self.first
        return self.start_y + self.spreader.velocity * moved * self.timestep

    def zone(self, step: int) -> Zone:
        """Where along y the spreader reaches from `step` to the next regroup:
        itself, and ahead of its front what it travels in the interval and
        the window's `ahead` (its push)."""
        assert self.spreader is not None and self.window is not None
        y = self.spreader_y(step)
        moving = self.spreader.velocity if step < self.pass_end else 0.0
        return Zone(
            back=y - self.spreader.behind,
            front=y + self.spreader.ahead + moving * self.window.interval + self.window.ahead,
        )

    def ends_early(self, state: WindowState) -> bool:
        """With the window's early end: after the regroup of `state`, the
        bodies of the measurement box are all frozen and the spreader's rear
        is the margin past the box's far end."""
        return (
            self.window is not None
            and self.window.early_end
            and state.step in state.early_end_steps
        )

    def segment_ends(self, every: int) -> list[int]:
        """Checkpoint segments, one ending where the pass does: a segment
        either moves the spreader or holds it. With the window, a segment
        ends at each regroup instead."""
        if self.window is not None:
            every = self.window.interval_steps(self.timestep)
        ends = segment_ends(self.first, self.pass_end, every)
        if self.last > self.pass_end:
            ends += segment_ends(self.pass_end, self.last, every)
        return ends

    @property
    def frame_every(self) -> int:
        """Steps between frames (`run.snapshots` of them over the run)."""
        return max(1, (self.last - self.first) // self.scene.snapshots)

    def frame_steps(self) -> list[int]:
        """The steps LAMMPS dumps a frame at: the multiples of `frame_every`
        in the run, the same whichever segment writes them."""
        every = self.frame_every
        return list(range(-(-self.first // every) * every, self.last + 1, every))

    @property
    def thermo_every(self) -> int:
        return max(1, int(round(self.scene.thermo_interval / self.timestep)))

    @property
    def dumped(self) -> str:
        """The group the run's bed is dumped with: the particles, and the
        rough base they lie on (the Voronoi cells of the bottom layer end
        at its spheres, not at the wall)."""
        return BED if self.bed.base_spheres else PARTICLES

    def deck(self, segment: Segment) -> str:
        """One segment of the run, continuing the bed's restart (at step
        `segment.first`): with the spreader and, at the end, a dump, or bare.
        A segment after the first starts from its checkpoint, which already
        holds what the spreader created."""
        scene, spreader, bed = self.scene, self.spreader, self.bed
        thermo = ["step", "atoms", "v_ke_per_body", "cpu"]
        restart = str(segment.restart or self.restart)
        lines = [
            "# powderbed spreading run"
            if spreader
            else "# powderbed bare bed run (throughput baseline)",
            f"read_restart {restart}",
            "fix mol all property/atom mol ghost yes",
            *scene.contact.pair_commands(),
            *common_commands(scene, self.timestep, self.comm_cutoff),
            f"group {PARTICLES} type 1:{bed.n_types}",
            *(bed_group_commands(bed) if bed.base_spheres else []),
            # the wall's per-atom contact history is restored from the restart
            scene.contact.bottom_wall_command("floor", PARTICLES),
            *(dam_commands(scene, self.dam_height) if self.dam_height > 0 else []),
        ]
        if spreader is None:
            lines.append(f"neigh_modify exclude molecule/intra {PARTICLES}")
        elif segment.start >= self.pass_end:
            lines += spreader.hold_commands(scene, self.start_y, self.held_y, bed)
            thermo += spreader.thermo_columns()
        else:
            first_segment = segment.restart is None
            lines += spreader.commands(scene, self.start_y, bed, first_segment)
            thermo += spreader.thermo_columns()
        bodies, infile = PARTICLES, f"{restart}.rigid"
        if self.window is not None and spreader is not None and segment.restart is not None:
            # the regroup before this segment chose its frozen bodies (the
            # first has none: nothing has been seen at rest yet)
            folder = segment.restart.parent
            infile = str(active_file(folder, segment.start))
            frozen = WindowState.read(window_file(folder, segment.start)).frozen
            if frozen:
                lines += freeze_commands(frozen, PARTICLES)
                bodies = ACTIVE
        lines += [
            "",
            *gravity_commands(scene.gravity),
            scene.rigid_command(bodies, infile),
            *body_energy_commands(bed.n_bodies),
            f"thermo_style custom {' '.join(thermo)}",
            "thermo_modify lost error flush yes",
            f"thermo {self.thermo_every}",
            *self.guard.commands(),
        ]
        if scene.ranks > 1:
            # cut the box where the atoms are, not in its middle: the bed fills
            # only part of it (the blade starts behind it, the box reaches above
            # it), and again as the spreader pushes the heap along (on one rank
            # rebalancing would only reorder the atoms, which changes a chaotic
            # run's digits)
            lines += [
                "balance 1.05 shift yz 20 1.02",
                f"fix rebalance all balance {self.thermo_every} 1.05 shift yz 20 1.02",
            ]
        lines.append(
            # time-dependent variables (the roller's) count from the run's first step
            f"run {segment.end} upto start {segment.first} stop {segment.last}"
        )
        if spreader and scene.snapshots > 0:
            lines.insert(-1, frames_command(PARTICLES, self.frame_every))
        if self.window is not None and spreader is not None:
            lines += end_commands(Path(CHECKPOINT_DIR), segment.end)
            if self.window.early_end and not segment.is_last:
                # the run's bed, should it end here
                lines.append(dump_command(self.dumped, str(early_dump(segment.end))))
        if spreader and segment.is_last:
            lines.append(dump_command(self.dumped, FINAL_DUMP))
        return "\n".join(lines) + "\n"


def bed_group_commands(bed: BedSummary) -> list[str]:
    """The rough base (never moved) and the group of the base and the
    particles (BED), the bed as the run dumps it."""
    return [
        *base_commands(BASE, bed.base_type),
        f"group {BED} union {PARTICLES} {BASE}",
    ]


def dam_commands(scene: Scene, height: float) -> list[str]:
    """A wall across the bed's far end (y = its length) up to `height`
    above the floor: the surface of a block one D thick, as the roller's
    cylinder is (infinite along x, so it has no ends to meet at the periodic
    boundary)."""
    y = scene.bed_length
    return [
        f"region dam block INF INF {fmt(y)} {fmt(y + scene.diameter)} INF "
        f"{fmt(scene.floor + height)} "
        "side out units box",
        scene.contact.region_wall_command("dam", PARTICLES, "dam"),
    ]


def early_dump(step: int) -> Path:
    """The bed at the end of a segment, kept in the checkpoint folder: the
    run's FINAL_DUMP if it ends there (the window's early end)."""
    return Path(CHECKPOINT_DIR) / f"step{step}.final"


def frames_command(group: str, every: int) -> str:
    """The run's frames: a dump of `group` every `every` steps, one file a
    frame, in the checkpoint folder (FRAMES)."""
    folder = f"{CHECKPOINT_DIR}/{FRAMES}"
    return (
        f"shell mkdir {folder}\n"
        f"dump frames {group} custom {every} {folder}/frame.*.dump id mol type x y z radius\n"
        'dump_modify frames format float "%.8g"'
    )


def check_frames(plan: SpreadPlan, workdir: Path, until: int) -> list[str]:
    """The names of the run's frames in its checkpoint folder: every one of
    `plan.frame_steps()` up to step `until` (where the run ended) must be
    there (a strip never shows a partial set)."""
    written = workdir / CHECKPOINT_DIR / FRAMES
    names = [f"frame.{step}.dump" for step in plan.frame_steps() if step <= until]
    missing = [name for name in names if not (written / name).exists()]
    if missing:
        raise RuntimeError(f"{workdir}: the run wrote no frame {missing}")
    return names


def collect_frames(workdir: Path, names: list[str]) -> None:
    """Move the frames `names` out of the checkpoint folder into FRAMES (a
    `directory()` output, which Snakemake deletes before it runs a job again:
    so only once the run's summary is written)."""
    frames = workdir / FRAMES
    frames.mkdir(exist_ok=True)
    for name in names:
        (workdir / CHECKPOINT_DIR / FRAMES / name).replace(frames / name)


def plan_spread(
    scene: Scene, spreader: Spreader, bed: BedInput, travel: Pass, out: Path, bare: bool
) -> SpreadPlan:
    """Place the spreader over the bed and write the files it needs."""
    summary = bed.summary
    y_start = spreader.start_y(bed_rear(bed.folder / BED_DUMP, spreader.gap), travel)
    files = [] if bare else spreader.prepare(Path(out), y_start, scene, summary)
    speed, source = _fastest_motion(None if bare else spreader, scene.gravity, summary.box_top)
    return SpreadPlan(
        scene=scene,
        spreader=None if bare else spreader,
        bed=summary,
        restart=Path(bed.restart).resolve(),
        start_y=y_start,
        duration=(spreader.end_y(travel) - y_start) / spreader.velocity,
        settle=travel.settle,
        # the same as the pour's when the scene's contact is the bed's
        timestep=scene.timestep_fraction * summary.collision_time,
        # the bare run keeps the spreader's ghost cutoff: the same communication
        comm_cutoff=scene.comm_cutoff(
            summary.ghost_cutoff, spreader.ghost_reach(scene.diameter) + scene.skin
        ),
        guard=Guard(
            scene_speed=speed,
            source=source,
            mean_body_mass=summary.mean_body_volume * scene.density,
            n_bodies=summary.n_bodies,
            check_every=collision_steps(scene.timestep_fraction),
            group=PARTICLES,
        ),
        inputs=[Path(bed.restart), Path(f"{bed.restart}.rigid"), *files],
        window=None if bare else scene.window,
        dam_height=travel.dam_height,
    )


def spread(
    scene: Scene,
    spreader: Spreader,
    bed: BedInput,
    travel: Pass,
    out: Path,
    inputs: dict,
    bare: bool = False,
) -> RunSummary:
    """Spread `bed` with `spreader` from its start to its end at its velocity,
    in folder `out` (FINAL_DUMP, RUN_SUMMARY, the deck and LAMMPS's log);
    or, `bare`, run the bed as long with no spreader and no output (the
    throughput baseline, `benchmarks/bench_spreading.py`). `inputs` are the
    config values the summary records besides the spreader's own (`section.key`)."""
    plan = plan_spread(scene, spreader, bed, travel, out, bare)
    workdir = Path(out)
    log = workdir / LAMMPS_LOG
    folder = workdir / CHECKPOINT_DIR

    states = []  # the regroups of the segments run here

    def regroup_after(segment: Segment) -> None:
        states.append(
            regroup(
                folder.resolve(),
                segment.start,
                segment.end,
                plan.window,
                plan.timestep,
                plan.zone(segment.end),
                first_bodies=Path(f"{bed.restart}.rigid"),
                first_spheres=bed.folder / BED_DUMP,
                gravity=scene.gravity,
                k_n=scene.contact.k_n,
                n_types=bed.summary.n_types,
            )
        )

    with plan.guard.explaining():
        resumed = run_in_segments(
            plan.deck,
            first=plan.first,
            ends=plan.segment_ends(scene.checkpoint_steps),
            workdir=workdir,
            deck_name="in.bare" if bare else "in.spread",
            log=log,
            inputs=plan.inputs,
            ranks=scene.ranks,
            launcher=scene.launcher,
            after=None if plan.window is None else regroup_after,
            finished=None if plan.window is None else lambda: plan.ends_early(states[-1]),
            # the window's settings change the segments after the first
            context={
                "window": None if plan.window is None else asdict(plan.window),
                "code": scene.code,
            },
        )
    end = states[-1].step if states else plan.last
    if end < plan.last:
        (workdir / early_dump(end)).replace(workdir / FINAL_DUMP)
    frames = check_frames(plan, workdir, until=end) if scene.snapshots > 0 and not bare else []
    window = WindowState(step=plan.last, frozen=[])
    if plan.window is not None:
        window = WindowState.read(window_file(folder, end))
        window.write(workdir / WINDOW_SUMMARY)
    result = RunSummary(
        # a bare run names the spreader whose travel it took
        spreader={**spreader.fields(), "spreader_start_y": plan.start_y},
        inputs=inputs,
        bed_bodies_poured=bed.summary.n_bodies,
        mean_body_volume=bed.summary.mean_body_volume,
        type_volumes=bed.summary.type_volumes,
        duration=plan.duration,
        timestep=plan.timestep,
        resumed_from_step=resumed,
        extra={}
        if bare
        else {
            **spreader.measured(log, plan.pass_end),
            "frozen_hits": window.hits,
            "frozen_fraction": window.frozen_fraction,
        },
        **loop_stats(log),
    )
    result.write(workdir / RUN_SUMMARY)
    # only now: a failure before the summary is written resumes from the checkpoints
    collect_frames(workdir, frames)
    discard_checkpoints(workdir)
    return result


def _fastest_motion(spreader: Spreader | None, gravity: float, top: float) -> tuple[float, str]:
    """The fastest motion a spreading scene drives, and which it is."""
    speeds = {"a fall from the top of the box": fall_speed(gravity, top)}
    if spreader is not None:
        speed, source = spreader.fastest_motion()
        speeds[source] = speed
    source = max(speeds, key=speeds.get)
    return speeds[source], source


def run_inputs(sections: dict[str, dict]) -> dict:
    """Every other input of a run as `section.key`, so each table row is self-contained."""
    return {f"{name}.{k}": v for name, values in sections.items() for k, v in values.items()}
