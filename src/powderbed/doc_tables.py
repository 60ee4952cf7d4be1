"""The tables of README.md and docs/*.md that come from the records (the
runs of docs/scene_study/runs.csv, the main job's tables in docs/main_job/),
written by code so that no number in them is typed by hand: each sits
between the markers

    <!-- generated: NAME -->
    ...
    <!-- end generated -->

and `python -m powderbed.doc_tables` rewrites every such block from the
record (`--check` only says which differ; tests/test_doc_tables.py fails
when one does).
"""

import argparse
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from powderbed.analysis.sweep import OBJECTIVES, difference, mean_interval
from powderbed.claims import (
    FLAT_HEIGHT,
    answer_claims,
    blade_name,
    claim_blades,
    claim_seeds,
    flat_length,
)
from powderbed.config import straight_edge
from powderbed.figures.readme_tables import markdown_table, readme_tables
from powderbed.measure_study import (
    chosen_objective,
    footprint_table,
    measure_table,
    paper_match,
    scene_runs,
)
from powderbed.prepare import load_config
from powderbed.scene_study import study_scene

ROOT = Path(__file__).resolve().parents[2]
RECORD = ROOT / "docs/scene_study/runs.csv"
# the main job's tables, copied from a finished `make run`'s results/tables
MAIN_JOB = ROOT / "docs/main_job"
# `make test`'s runs, timed alone: pytest's `--durations=0` lines and its
# result line, a file a run, named PAIR + a/b (the order within the pair) +
# "-" + the commit
SUITE_LOGS = ROOT / "docs/benchmarks/suite_logs"
SUITE_BASELINE = "702af9f"  # the commit issue 44 asked to halve the suite's time of
DOCS = (
    "README.md",
    "docs/model.md",
    "docs/results.md",
    "docs/performance.md",
    "docs/benchmarks/test_suite.md",
)
BLOCK = re.compile(r"(<!-- generated: (\w+) -->\n)(.*?)(<!-- end generated -->)", re.S)
# the measure study's scenes: the default's, and the longest rough bed
STUDY_SCENES = ((24.0, "rough"), (96.0, "rough"))
VELOCITY = 0.1


def _f(x: float, digits: int = 3) -> str:
    return "n/a" if not np.isfinite(x) else f"{x:.{digits}f}"


def _interval(d: float, lo: float, hi: float) -> str:
    if not np.isfinite(d):
        return ""
    return f"{d:+.3f} [{lo:+.3f}, {hi:+.3f}]" if np.isfinite(lo) else f"{d:+.3f}"


def _record() -> pd.DataFrame:
    return pd.read_csv(RECORD, dtype={"commit": str, "recorded": str, "warnings": str})


def measure_study() -> str:
    """Every layer measure of every blade on the study's scenes."""
    rows = []
    for length, scene in STUDY_SCENES:
        runs = scene_runs(_record(), length, scene, VELOCITY)
        for _, r in measure_table(runs).iterrows():
            if r["beds"] == 0:
                continue
            digits = 3 if r["measure"] != "layer_mass" else 4
            rows.append(
                [
                    f"{length:g} D {scene}",
                    r["measure"],
                    r["blade"],
                    str(int(r["beds"])),
                    f"{_f(r['mean'], digits)} +/- {_f(r['ci95'], digits)}",
                    _f(r["sd"], digits),
                    _interval(r.get("vs_edge", np.nan), r.get("vs_edge_lo"), r.get("vs_edge_hi")),
                ]
            )
    header = ["scene", "measure", "blade", "beds", "mean +/- 95 %", "sd over beds"]
    return markdown_table(header + ["minus the straight edge (paired by bed)"], rows)


def measure_choice() -> str:
    """Which packing fraction meets the paper's numbers, and the objective it chooses."""
    runs = scene_runs(_record(), *STUDY_SCENES[0], VELOCITY)
    bound = load_config(ROOT / "config/config.yaml")["paper_claims"]["same_bound"]
    match = paper_match(measure_table(runs), bound)
    rows = [
        [
            m["measure"],
            _verdict(m, "edge"),
            _verdict(m, "optimum"),
            f"{_f(m['range_lo'])}-{_f(m['range_hi'])}",
            _f(m["largest_sd"]),
        ]
        for _, m in match.iterrows()
    ]
    header = [
        "measure (24 D rough)",
        "straight edge minus 0.40",
        "optimum minus 0.58",
        "range of the blades' means (Fig. 6: 0.40-0.58)",
        "largest sd over beds",
    ]
    objective, why = chosen_objective(match)
    return markdown_table(header, rows) + f"\nChosen: `{objective}`, because {why}.\n"


def _verdict(m: pd.Series, name: str) -> str:
    if m[f"{name}_verdict"] == "not run":
        return "not run"
    d, half = m[f"{name}_minus_paper"], m[f"{name}_ci95"]
    return f"{d:+.3f} [{d - half:+.3f}, {d + half:+.3f}]: {m[f'{name}_verdict']}"


def footprint() -> str:
    """The layer measures' spread over the box's footprint and the whole bed."""
    runs = scene_runs(_record(), *STUDY_SCENES[0], VELOCITY)
    rows = [
        [r["measure"], str(r["blades"]), _f(r["sd_box"], 4), _f(r["sd_bed"], 4), _f(r["ratio"], 2)]
        for _, r in footprint_table(runs).iterrows()
    ]
    header = ["measure (24 D rough)", "blades pooled", "sd, box's y", "sd, bed less 2 D a side"]
    return markdown_table(header + ["ratio"], rows)


def _claims_scene() -> tuple[dict, float, float]:
    """The default config, its claims' bed length and their box's length (D)."""
    config = load_config(ROOT / "config/config.yaml")
    length = float(config["domain"]["bed_length"])
    box = study_scene(config, length, config["paper_claims"]["scene"])["analysis"]["box"]["y"]
    return config, length, box[1] - box[0]


def blade_bottoms() -> str:
    """Each blade of the default's claims: its bottom (Eq. 6's head within
    FLAT_HEIGHT of its lowest point) against the box it passes over."""
    config, length, box = _claims_scene()
    claims = config["paper_claims"]
    blades = claim_blades(claims["claims"], straight_edge(config), claims["velocity"])
    rows = [
        [
            blade_name((b.n_s, b.a_s, b.b_s)),
            f"{2 * b.a_s:g} D",
            f"{flat_length(b.n_s, b.a_s, b.b_s):.1f} D",
            f"{flat_length(b.n_s, b.a_s, b.b_s) / box:.2f}",
        ]
        for b in blades.sort_values(["n_s", "a_s"]).itertuples()
    ]
    header = [
        "blade",
        "thickness (2 a_s)",
        f"bottom (within {FLAT_HEIGHT:g} D of its lowest point)",
    ]
    return markdown_table(
        header + [f"bottom / the box's {box:g} D (of the {length:g} D bed)"], rows
    )


def paper_claims() -> str:
    """The default config's claims answered on the record (its claims' scene)."""
    config, length, box = _claims_scene()
    claims = config["paper_claims"]
    runs = scene_runs(_record(), length, claims["scene"], claims["velocity"], claim_seeds(claims))
    table, _ = answer_claims(
        runs,
        claims["claims"],
        objective=config["analysis"]["objective"],
        straight_edge=straight_edge(config),
        velocity=claims["velocity"],
        bound=claims["same_bound"],
        box_length=box,
    )
    rows = [
        [r["claim"], r["figure"], r["says"], r["comparisons"], r["verdict"]]
        for _, r in table.iterrows()
    ]
    measure = OBJECTIVES[config["analysis"]["objective"]]
    header = ["claim", "figure", "the paper says", f"on {measure} (95 %, paired by bed)"]
    return markdown_table(header + ["verdict"], rows)


def main_job_tables() -> str:
    """The README's tables (powderbed.figures.readme_tables) from the main
    job's tables as recorded in MAIN_JOB: its `blade_summary.csv` and its
    spreading table."""
    summary = pd.read_csv(MAIN_JOB / "blade_summary.csv")
    spreading = pd.read_csv(MAIN_JOB / "spreading.csv")
    return readme_tables(summary, spreading)


def table2() -> str:
    """Table 2 (the grains' stair-step errors) from the main job's
    `table2_discretisation.csv` as recorded in MAIN_JOB."""
    t = pd.read_csv(MAIN_JOB / "table2_discretisation.csv")
    rows = [
        [
            r.grain.removeprefix("grain"),
            f"{r.volume_error_x1e4:.2f}",
            f"{r.inertia_error_2norm_x1e3:.2f}",
            f"{r.inertia_error_infnorm_x1e3:.2f}",
        ]
        for r in t.itertuples()
    ]
    header = ["grain", "V error x 1e4", "I error 2-norm x 1e3", "I error inf-norm x 1e3"]
    return markdown_table(header, rows)


def _first_pours(scene: str) -> pd.DataFrame:
    """The 24 D beds 101-103 of `scene` as first poured: the record's runs
    without a pour digest."""
    runs = scene_runs(_record(), 24.0, scene, VELOCITY, seeds=[101, 102, 103])
    return runs[~runs["seed"].astype(str).str.contains("/")].sort_values("seed")


def default_scenes() -> str:
    """The default bed on the smooth wall and the rough base, first pours:
    each blade's phi_s, its paired difference to the straight edge, epsilon,
    the layer's solid height, the floor slip, the bodies in the box and the
    core-seconds of a run (LAMMPS's wall time times its ranks)."""
    rows = []
    for scene in ("smooth", "rough"):
        runs = _first_pours(scene)
        runs = runs[np.isinf(runs["n_s"]) | (runs["a_s"] == 10.0)]
        edge = runs[np.isinf(runs["n_s"])].set_index("seed")
        for blade, of in sorted(runs.groupby("blade"), key=lambda g: g[0] != "straight edge"):
            d = of["material.sphere_diameter"].iloc[0]
            phi, eps = mean_interval(of["phi_s"]), mean_interval(of["epsilon"])
            slip = mean_interval(of["floor_slip"] / d)
            vs = (
                difference(of.set_index("seed")["phi_s"], edge["phi_s"])
                if blade != "straight edge"
                else {"difference": np.nan, "lo": np.nan, "hi": np.nan}
            )
            rows.append(
                [
                    scene,
                    blade,
                    f"{phi['mean']:.3f} +/- {phi['ci95']:.3f}",
                    _interval(vs["difference"], vs["lo"], vs["hi"]),
                    f"{eps['mean']:.3f} +/- {eps['ci95']:.3f}",
                    f"{(of['layer_solid_height'] / d).mean():.2f} D",
                    f"{slip['mean']:+.2f} +/- {slip['ci95']:.2f} D",
                    f"{of['n_bodies'].mean():.0f}",
                    f"{(of['wall_seconds'] * of['ranks']).mean():.0f}",
                ]
            )
    header = ["scene", "blade", "phi_s (box)", "phi_s - straight edge (paired)", "epsilon"]
    header += ["layer solid height", "floor_slip", "bodies in the box", "core-s a run"]
    return markdown_table(header, rows)


def floor_lift() -> str:
    """The 24 D beds 101-103 as first poured (the record's runs without a
    pour digest) on the smooth wall and the rough base, the blades run on
    both: each bed's phi_s with the box from the floor and from 1 D above it
    (`phi_s_lifted`)."""
    first = {scene: _first_pours(scene) for scene in ("smooth", "rough")}
    both = sorted(set(first["smooth"]["blade"]) & set(first["rough"]["blade"]), reverse=True)
    rows = [
        [scene, blade] + [" / ".join(f"{v:.3f}" for v in of[m]) for m in ("phi_s", "phi_s_lifted")]
        for scene in first
        for blade in both
        for of in [first[scene][first[scene]["blade"] == blade]]
    ]
    header = ["scene", "blade", "phi_s, box from the floor", "phi_s, box from 1 D above it"]
    return markdown_table(header, rows)


_DURATION = re.compile(r"^([\d.]+)s (?:setup|call|teardown)\s+(tests/\S+?\.py)::", re.M)
_RESULT = re.compile(r"^(\d+ passed(?:, \d+ \w+)*) in ([\d.]+)s", re.M)


def _suite_runs() -> list[dict]:
    """Each logged suite run: its pair, commit, result, wall time and each
    file's sum of its tests' setup, call and teardown times (s)."""
    runs = []
    for log in sorted(SUITE_LOGS.glob("*.txt")):
        text = log.read_text()
        result = _RESULT.search(text)
        if result is None:
            raise ValueError(f"{log}: no pytest result line ('N passed ... in S s')")
        files: dict[str, float] = {}
        for seconds, name in _DURATION.findall(text):
            files[name] = files.get(name, 0.0) + float(seconds)
        pair, commit = log.stem.split("-", 1)
        runs.append(
            {"pair": pair[:-1], "order": pair[-1], "commit": commit, "tests": result[1]}
            | {"wall": float(result[2]), "summed": sum(files.values()), "files": files}
        )
    return runs


def _pairs() -> list[tuple[dict, dict]]:
    """(the baseline's run, the other commit's run) of each pair."""
    runs = _suite_runs()
    pairs = []
    for pair in dict.fromkeys(r["pair"] for r in runs):
        of = [r for r in runs if r["pair"] == pair]
        base = [r for r in of if r["commit"] == SUITE_BASELINE]
        other = [r for r in of if r["commit"] != SUITE_BASELINE]
        if len(of) != 2 or len(base) != 1:
            raise ValueError(f"{SUITE_LOGS}: pair {pair} is not {SUITE_BASELINE} and one other run")
        pairs.append((base[0], other[0]))
    return pairs


def suite_times() -> str:
    """Each pair's wall time and summed time, the other commit's over the baseline's."""
    rows = []
    for base, other in _pairs():
        order = "after" if base["order"] < other["order"] else "before"
        rows.append(
            [
                f"{other['commit']} ({other['tests']}), {order} {SUITE_BASELINE}",
                f"{other['wall']:.0f} s; {base['wall']:.0f} s",
                f"{other['wall'] / base['wall']:.2f}",
                f"{other['summed']:.0f} s; {base['summed']:.0f} s",
                f"{other['summed'] / base['summed']:.2f}",
            ]
        )
    header = [
        "run; the baseline's beside it",
        "wall time",
        "ratio",
        "summed over the tests",
        "ratio",
    ]
    return markdown_table(header, rows)


def _file_cell(name: str, base: dict, other: dict) -> str:
    """A file's summed time in the other run, its ratio to the baseline's, and the baseline's."""
    mine, theirs = other["files"].get(name, 0.0), base["files"].get(name, 0.0)
    if not theirs:
        return f"{mine:.0f} s; -"
    return f"{mine:.0f} s ({mine / theirs:.2f}); {theirs:.0f} s"


def suite_files() -> str:
    """Each file's summed time in each pair (the files of 5 s or more in any
    run), the longest of the first pair's baseline run first."""
    pairs = _pairs()
    runs = [r for pair in pairs for r in pair]
    names = {name for r in runs for name, seconds in r["files"].items() if seconds >= 5}
    first = pairs[0][0]["files"]
    rows = [
        [f"`{name}`"] + [_file_cell(name, base, other) for base, other in pairs]
        for name in sorted(names, key=lambda n: (-first.get(n, 0.0), n))  # a set: ties by name
    ]
    header = ["file"] + [f"pair {b['pair']}: {o['commit']}; {SUITE_BASELINE}" for b, o in pairs]
    return markdown_table(header, rows)


TABLES = {
    "suite_times": suite_times,
    "suite_files": suite_files,
    "measure_study": measure_study,
    "measure_choice": measure_choice,
    "footprint": footprint,
    "paper_claims": paper_claims,
    "blade_bottoms": blade_bottoms,
    "readme_tables": main_job_tables,
    "floor_lift": floor_lift,
    "default_scenes": default_scenes,
    "table2": table2,
}


def rendered(text: str) -> str:
    """`text` with every generated block rewritten."""

    def block(m: re.Match) -> str:
        if m[2] not in TABLES:
            raise ValueError(f"no generated table {m[2]!r} (known: {', '.join(TABLES)})")
        return m[1] + TABLES[m[2]]() + m[4]

    return BLOCK.sub(block, text)


def stale(path: Path) -> list[str]:
    """The names of `path`'s generated blocks that differ from what the record gives."""
    text = path.read_text()
    fresh = {m[2]: m[3] for m in BLOCK.finditer(rendered(text))}
    return [m[2] for m in BLOCK.finditer(text) if m[3] != fresh[m[2]]]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if stale")
    args = parser.parse_args(argv)
    out = 0
    for doc in DOCS:
        path = ROOT / doc
        if args.check:
            names = stale(path)
            if names:
                print(f"{doc}: stale tables {', '.join(names)}")
                out = 1
        else:
            path.write_text(rendered(path.read_text()))
    return out


if __name__ == "__main__":
    sys.exit(main())
