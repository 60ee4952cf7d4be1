"""Per-file times of test-suite runs, from pytest's `--durations=0` output.

    python benchmarks/suite_files.py LABEL=LOG [LABEL=LOG ...]

Each LOG is the output of `pytest -q -n 2 --dist loadfile -m "not cluster"
--durations=0` (docs/benchmarks/suite_logs/ keeps those the docs quote).
Prints a markdown table: the tests, the wall time, the sum over the tests
and each file's sum of its tests' setup, call and teardown times (s), and,
for every run after the first, its ratio to the first.
"""

import re
import sys
from collections import defaultdict
from pathlib import Path

DURATION = re.compile(r"^([\d.]+)s (?:setup|call|teardown)\s+(tests/\S+?\.py)::")
RESULT = re.compile(r"^(\d+ passed(?:, \d+ \w+)*) in ([\d.]+)s")


def suite_times(log: Path) -> tuple[str, float, dict[str, float]]:
    """The result line's counts, the wall time and each file's summed time."""
    files: dict[str, float] = defaultdict(float)
    counts, wall = "", float("nan")
    for line in log.read_text().splitlines():
        if m := DURATION.match(line):
            files[m[2]] += float(m[1])
        elif m := RESULT.match(line):
            counts, wall = m[1], float(m[2])
    if not counts:
        raise SystemExit(f"{log}: no pytest result line ('N passed ... in S s')")
    return counts, wall, dict(files)


def main(args: list[str]) -> None:
    if not args or any("=" not in a for a in args):
        raise SystemExit(__doc__)
    runs = {label: suite_times(Path(log)) for label, log in (a.split("=", 1) for a in args)}
    first = next(iter(runs.values()))
    longest = sorted(first[2], key=lambda f: -first[2][f])
    longest += sorted({f for _, _, files in runs.values() for f in files} - set(longest))

    def cell(value: float, base: float, first_run: bool) -> str:
        return f"{value:.0f} s" if first_run else f"{value:.0f} s ({value / base:.2f})"

    print("| | " + " | ".join(runs) + " |")
    print("| --- |" + " --- |" * len(runs))
    print("| tests | " + " | ".join(counts for counts, _, _ in runs.values()) + " |")
    rows = [("wall time", lambda r: r[1]), ("summed over the tests", lambda r: sum(r[2].values()))]
    rows += [(f, lambda r, f=f: r[2].get(f, 0.0)) for f in longest if first[2].get(f, 0.0) >= 5]
    for name, value in rows:
        cells = [cell(value(r), value(first), i == 0) for i, r in enumerate(runs.values())]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
