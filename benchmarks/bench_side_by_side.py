"""What a spreading run's throughput loses beside another run, by bed size.

On a 2-core machine the workflow runs two spreading runs side by side, one
core each. The scene study's 96 D runs took 1.5-2.6 times the core-seconds
the cost model predicts from the 24 D main job, while its 48 D runs took
what it predicts (benchmarks/study_cost.py). This measures whether that is
the bed's size alone or the pair: the first STEPS steps of each finished
run's deck (its `in.spread`, from its bed's restart; no dumps, no restart
written) on one rank, alone and then as two copies side by side, REPEATS
times, alternating. It prints atom-steps per second (LAMMPS's loop time) and
the ratios: pair over alone for each run, and each run alone over the first
run alone. Run it alone on the machine.

Usage: python benchmarks/bench_side_by_side.py RUN_DIR [RUN_DIR ...]
       [--steps 20000] [--repeats 2] [--workdir DIR]
e.g.   python benchmarks/bench_side_by_side.py \\
         "results/scene_study/rods/L24.0/rough/seed103/blade/n_s~inf/a_s~1.0/b_s~1.0/velocity~0.1" \\
         "results/scene_study/rods/L96.0/rough/seed103/blade/n_s~inf/a_s~1.0/b_s~1.0/velocity~0.1"
"""

import argparse
import re
import shutil
import statistics
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from powderbed.dem.engine import loop_stats, run_lammps

RUN_LINE = re.compile(r"^run (\d+) upto start (\d+) stop (\d+)$")
# what a full run writes and this benchmark does not
DROPPED = ("shell mkdir", "dump ", "dump_modify", "write_restart")


def short_deck(run: Path, steps: int, into: Path) -> Path:
    """The run's deck cut to its first `steps` steps, in `into` with its blade."""
    into.mkdir(parents=True, exist_ok=True)
    shutil.copy(run / "blade.data", into / "blade.data")
    lines = []
    for line in (run / "in.spread").read_text().splitlines():
        if line.startswith(DROPPED):
            continue
        m = RUN_LINE.match(line)
        if m:
            start, stop = int(m.group(2)), int(m.group(3))
            line = f"run {start + steps} upto start {start} stop {stop}"
            lines.append(line)
            break  # the first segment only: what follows resumes later ones
        lines.append(line)
    deck = into / "in.short"
    deck.write_text("\n".join(lines) + "\n")
    return deck


def run_together(decks: list[Path]) -> list[float]:
    """Start every deck at once, one rank each; atom-steps per second of each."""
    logs = [deck.parent / f"log.{i}.lammps" for i, deck in enumerate(decks)]
    with ThreadPoolExecutor(len(decks)) as pool:
        list(pool.map(run_lammps, decks, logs))
    return [loop_stats(log)["atom_steps_per_second"] for log in logs]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--workdir", type=Path, default=None)
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="side_by_side_"))
    decks = {run: short_deck(run, args.steps, work / f"run{i}") for i, run in enumerate(args.runs)}
    alone = {run: [] for run in args.runs}
    pair = {run: [] for run in args.runs}
    for repeat in range(args.repeats):
        for run, deck in decks.items():
            alone[run] += run_together([deck])
            twin = work / f"twin{repeat}" / deck.parent.name
            twin_deck = short_deck(run, args.steps, twin)
            pair[run] += run_together([deck, twin_deck])
            print(
                f"repeat {repeat + 1}: {run}: alone {alone[run][-1]:.3g}, "
                f"pair {pair[run][-2]:.3g} / {pair[run][-1]:.3g} atom-steps/s",
                flush=True,
            )
    first = statistics.median(alone[args.runs[0]])
    print(
        f"\n{args.steps} steps from each run's start, one rank, {args.repeats} repeats "
        "(medians; atom-steps per second):"
    )
    print("run | atoms | alone | side by side | pair / alone | alone / first run's alone")
    for run in args.runs:
        a, p = statistics.median(alone[run]), statistics.median(pair[run])
        atoms = loop_stats(decks[run].parent / "log.0.lammps")["atoms"]
        print(f"{run} | {atoms} | {a:.3g} | {p:.3g} | {p / a:.2f} | {a / first:.2f}")


if __name__ == "__main__":
    main()
