"""The scene study (`snakemake scene_study_rods`, config `scene_study`): the
straight edge and the study's blades on beds of each length and scene, with
replicates, at each of its velocities. It says from which length on, and on
which scene, the answer stops changing, and so which scene the default can
be (issue 28). Its `grains` section does the same for the grain study's scene
(`snakemake scene_study_grains`): the grain study's blade as configured (the
paper's, not scaled with the bed) and the roller on grain beds of each of its
lengths and scenes, judged by the same rule.

A scene is the rod scene (or the grain study's) with the bed `length` D long (the width stays) and
the measurement box along y scaled with it, and a study scene's overrides
applied: named sets of dotted keys of the scene's sections (`domain.floor: rough`,
`spreading.dam_height: 3.0`). Each scene is compared with the reference:
the longest bed in the `reference_scene`."""

import copy

import numpy as np
import pandas as pd

from powderbed.analysis.bed import SLIP_BOUND
from powderbed.analysis.sweep import (
    MEASURES,
    SHAPE,
    beds_to_bound,
    blade_summary,
    difference,
    holm,
    mean_interval,
    upper_sd,
)
from powderbed.config import scene, straight_edge
from powderbed.fidelity import set_knob
from powderbed.spreaders.runs import SWEEP_COLUMNS

# a scene gives the reference's answer when the 95 % interval of its
# difference lies within these of 0 (phi_s: absolute; the layer's solid
# height: relative to the reference's)
SAME_PHI_S = 0.01
SAME_LAYER = 0.01
COMPARED = ("phi_s", "layer_solid_height")
# reported against the reference too, but not part of `same_as_reference`:
# phi_s without the bottom layer, which compares floors alike (the wall's
# void lies in the bottom layer's cells on a flat wall, in the base's on the
# rough base), where the paper's phi_s carries each floor's wall layer
ALSO_COMPARED = ("phi_s_lifted",)


# what tells one spreader of a study from another in its runs: the rods'
# blades by their shape and V, the grain study's blade and roller by kind and V
STUDY_KEYS = {"rods": SHAPE, "grains": ["spreader", "velocity"]}


def study_mixes(config: dict) -> list[str]:
    """The mixes the config has a study of: the rods' with a `scene_study`
    section, the grains' too with its `grains` section."""
    study = config.get("scene_study")
    if not study:
        return []
    return ["rods", "grains"] if "grains" in study else ["rods"]


def study_of(config: dict, mix: str = "rods") -> dict:
    """The study's settings for `mix`: the rods' are `scene_study`'s; the
    grains' are its `grains` section's lengths and seeds, with the scenes it
    names (their overrides `scene_study.scenes`') and the rest shared."""
    study = config["scene_study"]
    if mix == "rods":
        return study
    grains = study["grains"]
    scenes = {name: study["scenes"][name] for name in grains["scenes"]}
    shared = {k: v for k, v in study.items() if k not in ("blades", "grains")}
    return {**shared, **grains, "scenes": scenes}


def study_scene(
    config: dict, length: float, name: str, seed: int | None = None, mix: str = "rods"
) -> dict:
    """The scene of `mix` (powderbed.config.scene) with a bed `length` D long
    in the study's scene `name`: the box along y times length / the mix's own
    bed length, then the scene's overrides (the width, the bed's thickness, the
    gap and the spreaders stay)."""
    out = copy.deepcopy(scene(config, mix, seed))
    scale = length / out["domain"]["bed_length"]
    out["domain"]["bed_length"] = length
    out["analysis"]["box"]["y"] = [y * scale for y in out["analysis"]["box"]["y"]]
    # check_config has checked every scene's keys
    for dotted, value in config["scene_study"]["scenes"][name].items():
        set_knob(out, dotted, value)
    return out


def bed_scene(config: dict, length: float, name: str, mix: str = "rods") -> str:
    """The scene whose beds scene `name`'s runs spread at `length`: the first
    of the study's scenes with the same bed (domain and bed sections), so that
    scenes that differ only in the spreading (a dam) spread the same pours,
    and their difference is paired by bed."""

    def bed(of: str) -> tuple:
        s = study_scene(config, length, of, mix=mix)
        return s["domain"], s["bed"]

    return next(f for f in study_of(config, mix)["scenes"] if bed(f) == bed(name))


def study_blades(config: dict) -> pd.DataFrame:
    """Every blade run on each bed: the study's blades and the straight
    edge (powderbed.config.straight_edge), each at every velocity of the study."""
    study = config["scene_study"]
    shapes = [*study["blades"], straight_edge(config)]
    rows = [{**shape, "velocity": v} for v in study["velocities"] for shape in shapes]
    return pd.DataFrame(rows, columns=SWEEP_COLUMNS).astype(float)


def grain_blades(config: dict) -> pd.DataFrame:
    """The blade runs on each grain bed of the study: the grain study's
    blade as configured (`grain_study.blade`, the paper's, the same at every
    length) at each of the study's velocities; the roller runs at the same."""
    blade = {k: float(v) for k, v in config["grain_study"]["blade"].items()}
    rows = [{**blade, "velocity": v} for v in config["scene_study"]["velocities"]]
    return pd.DataFrame(rows, columns=SWEEP_COLUMNS).astype(float)


def study_blade_runs(config: dict, mix: str) -> pd.DataFrame:
    """The blade runs on each bed of `mix`'s study (n_s, a_s, b_s, V)."""
    return study_blades(config) if mix == "rods" else grain_blades(config)


def study_blade_settings(config: dict, mix: str = "rods") -> dict:
    """`blade` of the study's blade runs of `mix`: the grains' top is their
    section's `blade_top`, above the paper's head."""
    if mix == "rods":
        return config["blade"]
    return {**config["blade"], "top": config["scene_study"]["grains"]["blade_top"]}


def spreader_summary(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """One row per spreader (`keys`) over its beds: each of MEASURES as
    mean, standard error and 95 % half-width (mean_interval), the runs and
    the beds with a phi_s; and, for a blade, its phi_s minus the roller's at
    the same V, paired by bed (`phi_s_vs_roller`, `_lo`, `_hi`, `_p`): the
    grain study's question (Fig. 11)."""
    rows = []
    for key, group in runs.groupby(keys, sort=False):
        row = {
            **dict(zip(keys, key)),
            "runs": len(group),
            "beds": int(group["phi_s"].notna().sum()),
        }
        for column in (m for m in MEASURES if m in group):
            m = mean_interval(group[column])
            row |= {f"{column}_{k}": m[k] for k in ("mean", "se", "ci95")}
        if row.get("spreader") == "blade":
            roller = runs[(runs["spreader"] == "roller") & (runs["velocity"] == row["velocity"])]
            d = difference(group.set_index("seed")["phi_s"], roller.set_index("seed")["phi_s"])
            row |= _interval_columns("phi_s_vs_roller", d)
        rows.append(row)
    return pd.DataFrame(rows)


def scene_study_table(table: pd.DataFrame, keys: list[str] = SHAPE) -> pd.DataFrame:
    """The summary of each scene (the analysed runs, with `bed_length` and
    `scene`): `blade_summary` of the rods' blades, `spreader_summary` of
    other spreaders (`keys`: STUDY_KEYS); and what a run of each cost there
    (`core_seconds_mean`: LAMMPS's wall time times its ranks, over the
    beds): the default scene is the cheapest that gives the reference's
    answer."""
    parts = []
    for (length, name), runs in table.groupby(["bed_length", "scene"], sort=False):
        summary = (
            blade_summary(
                runs,
                # the scene study's rule is on the box's phi_s (issue 28)
                objective="phi_s",
                study=f"the scene study's {length:g} D bed in the {name} scene",
            )
            if keys == SHAPE
            else spreader_summary(runs, keys)
        )
        summary.insert(0, "bed_length", length)
        summary.insert(1, "scene", name)
        cost = (runs["wall_seconds"] * runs["ranks"]).groupby([runs[k] for k in keys]).mean()
        keys_index = pd.MultiIndex.from_frame(summary[keys])
        summary["core_seconds_mean"] = cost.reindex(keys_index).to_numpy()
        parts.append(summary)
    return pd.concat(parts, ignore_index=True)


def _interval_columns(name: str, d: dict) -> dict:
    """A `difference`'s value, 95 % interval and p as the columns `name`,
    `name_lo`, `name_hi` and `name_p` of a table's row."""
    return {
        name: d["difference"],
        f"{name}_lo": d["lo"],
        f"{name}_hi": d["hi"],
        f"{name}_p": d["p"],
    }


def against_reference(
    table: pd.DataFrame, reference: tuple[float, str], keys: list[str] = SHAPE
) -> pd.DataFrame:
    """Each scene's blade runs against the same blade's on the `reference`
    scene (bed length, scene): the difference of each COMPARED measure with
    its 95 % interval (Welch's: the beds of two scenes are different pours),
    and `same` where every interval lies within SAME_PHI_S (phi_s) and
    SAME_LAYER of the reference's value (the layer); and the difference of
    each of ALSO_COMPARED the table holds, outside `same`. With three beds a side
    and the spread of +/- 0.02 a bed, a phi_s interval is about +/- 0.04:
    `same` then needs more beds, and says so by being False; `{measure}_beds_to_same`
    says how many a side (beds_to_bound, were the difference and the spreads
    the measured ones), `_upper` at the 95 % upper bound of each spread."""
    ref = table[(table["bed_length"] == reference[0]) & (table["scene"] == reference[1])]
    rows = []
    for (length, name, *key), runs in table.groupby(["bed_length", "scene", *keys], sort=False):
        if (length, name) == reference:
            continue
        mine = ref[(ref[keys] == key).all(axis=1)]
        row = {"bed_length": length, "scene": name, **dict(zip(keys, key))}
        same = len(mine) > 0
        for measure in (*COMPARED, *(m for m in ALSO_COMPARED if m in table)):
            d = difference(
                runs.set_index("seed")[measure], mine.set_index("seed")[measure], paired=False
            )
            row |= _interval_columns(f"{measure}_vs_reference", d)
            if measure in COMPARED:
                bound = SAME_PHI_S if measure == "phi_s" else SAME_LAYER * mine[measure].mean()
                same &= bool(np.isfinite(d["lo"]) and -bound <= d["lo"] and d["hi"] <= bound)
                sides = [(x[measure].std(ddof=1), x[measure].count()) for x in (runs, mine)]
                row[f"{measure}_beds_to_same"] = beds_to_bound(
                    d["difference"], *(sd for sd, _ in sides), bound
                )
                row[f"{measure}_beds_to_same_upper"] = beds_to_bound(
                    d["difference"], *(upper_sd(sd, n) for sd, n in sides), bound
                )
        rows.append(row | {"same_as_reference": same})
    return pd.DataFrame(rows)


# what runs on the same beds (a dam on another scene's pours, another V on
# the same pours) are compared on, bed by bed
PAIRED = (*COMPARED, *ALSO_COMPARED, "floor_slip")


def _paired(runs: pd.DataFrame, other: pd.DataFrame, suffix: str) -> dict:
    """runs - other for each of PAIRED the runs hold, by seed: the
    difference, its 95 % interval and p (`{measure}_{suffix}`, `_lo`, `_hi`,
    `_p`), and the beds paired (`pairs`; with fewer than two shared beds the
    interval is Welch's and `pairs` is 0)."""
    row = {}
    for measure in (m for m in PAIRED if m in runs):
        d = difference(runs.set_index("seed")[measure], other.set_index("seed")[measure])
        row |= _interval_columns(f"{measure}_{suffix}", d)
    return row | {"pairs": d["pairs"]}


def _rows(rows: list[dict], keys: list[str]) -> pd.DataFrame:
    """The rows as a table; with none, a table of the key columns alone (a
    CSV with a header, which pandas reads back)."""
    return pd.DataFrame(rows) if rows else pd.DataFrame(columns=keys)


def on_same_pours(table: pd.DataFrame, keys: list[str] = SHAPE) -> pd.DataFrame:
    """Each scene whose runs spread another scene's pours (`bed_scene` in the
    runs, bed_scene's: a dam on the smooth scene's beds) against that scene's
    runs of the same blade at the same length, paired by bed (`_paired`,
    suffix `vs_pours`): what the scene's own spreading (the dam's wall)
    changes, without the spread between pours. A run without `bed_scene`
    (recorded before the dam) spread its own scene's pour."""
    own = table["scene"]
    table = table.assign(bed_scene=table["bed_scene"].fillna(own) if "bed_scene" in table else own)
    rows = []
    for (length, name, pours, *key), runs in table.groupby(
        ["bed_length", "scene", "bed_scene", *keys], sort=False
    ):
        if pours == name:
            continue
        on = table[
            (table["bed_length"] == length)
            & (table["scene"] == pours)
            & (table[keys] == key).all(axis=1)
        ]
        row = {"bed_length": length, "scene": name, "on_pours_of": pours, **dict(zip(keys, key))}
        rows.append(row | _paired(runs, on, "vs_pours"))
    return _rows(rows, ["bed_length", "scene", "on_pours_of", *keys])


def against_velocity(table: pd.DataFrame, velocity: float, keys: list[str] = SHAPE) -> pd.DataFrame:
    """Each scene's blade runs at another V against the same blade's at
    `velocity` on the same beds, paired by bed (`_paired`, suffix
    `vs_velocity`): what the spreader's speed changes, without the spread
    between pours."""
    blade = [k for k in keys if k != "velocity"]
    rows = []
    for (length, name, *key), runs in table.groupby(["bed_length", "scene", *keys], sort=False):
        if key[-1] == velocity:
            continue
        at = table[
            (table["bed_length"] == length)
            & (table["scene"] == name)
            & (table[blade] == key[:-1]).all(axis=1)
            & (table["velocity"] == velocity)
        ]
        row = {"bed_length": length, "scene": name, **dict(zip(keys, key))}
        rows.append(row | {"against_velocity": velocity} | _paired(runs, at, "vs_velocity"))
    return _rows(rows, ["bed_length", "scene", *keys, "against_velocity"])


def reference_scene(config: dict, mix: str = "rods") -> tuple[float, str]:
    """The study's reference: its longest bed on its `reference_scene`."""
    study = study_of(config, mix)
    return float(max(study["lengths"])), study["reference_scene"]


def scene_decision(runs: pd.DataFrame, keys: list[str] = SHAPE) -> pd.DataFrame:
    """The rule for the default scene, applied to the analysed runs: a row
    per scene (bed length, scene). A scene *holds* when no run's bottom
    layer slid more than SLIP_BOUND D along the floor (`floor_slip_max`, in
    D), and *converged* when every blade gives the longest bed's answer in
    the same scene (`against_reference`'s `same_as_reference`; the longest
    bed is its own answer), provided that scene has been run on the study's
    longest bed: a scene measured on shorter beds only cannot show that its
    answer has stopped changing with the length. It qualifies when both hold; `core_seconds` is
    what one bed of its blade runs costs (the sum of the blades' means), and
    `chosen` marks the cheapest that qualifies (none, when none does).
    `differs` marks a scene the beds show to differ: some blade's phi_s or
    layer differs at 5 % for the scene's family of comparisons (Holm's
    adjustment over its blades and COMPARED). A scene that has neither
    `converged` nor `differs` has too few beds to tell. Each scene is
    compared with its own longest bed, so that a scene that holds is not
    judged by one that slides; the study's tables still compare every scene
    with the reference scene's.

    `beds_to_converge` is how many beds a side the scene and its longest
    bed would need to show it converged, were the differences and spreads
    the measured ones (`_upper`: at the upper bounds of the spreads; NaN
    when no number would, and for the longest bed). `provisional` marks the
    cheapest scene that holds and is not shown to differ: where it is not
    the chosen one, the beds cannot yet tell whether it gives the longest
    bed's answer, and `beds_to_converge` says how many would. Only the
    blades the scene's longest bed has are compared, counted and costed
    (`_blades_of_longest`).
    """
    slip = runs["floor_slip"] / runs["material.sphere_diameter"]
    core_s = runs["wall_seconds"] * runs["ranks"]
    runs = runs.assign(slip_d=slip, core_s=core_s)
    rows = []
    study_longest = float(runs["bed_length"].max())
    for name, in_scene in runs.groupby("scene", sort=False):
        longest = float(in_scene["bed_length"].max())
        ruled = _blades_of_longest(in_scene, longest, keys)
        compared = against_reference(ruled, (longest, name), keys)
        for length, scene_runs in in_scene.groupby("bed_length"):
            # a scene measured at one length has nothing to compare
            mine = compared[compared["bed_length"] == length] if len(compared) else compared
            ruled_runs = ruled[ruled["bed_length"] == length]
            same = mine.get("same_as_reference", pd.Series(dtype=bool))
            p = mine.reindex(columns=[f"{m}_vs_reference_p" for m in COMPARED]).to_numpy().ravel()
            rows.append(
                {
                    "bed_length": length,
                    "scene": name,
                    "longest_in_scene": longest,
                    "beds": int(ruled_runs.groupby(keys)["seed"].nunique().min()),
                    "floor_slip_max": float(scene_runs["slip_d"].max()),
                    # a run with no slip measured (no bottom layer in its box) holds nothing
                    "holds": bool(
                        scene_runs["slip_d"].notna().all()
                        and scene_runs["slip_d"].max() <= SLIP_BOUND
                    ),
                    "converged": bool(
                        longest == study_longest
                        and (length == longest or (len(same) and same.all()))
                    ),
                    "differs": bool((holm(p) < 0.05).any()),
                    "core_seconds": float(ruled_runs.groupby(keys)["core_s"].mean().sum()),
                    **{
                        f"beds_to_converge{suffix}": _most_beds(mine, suffix)
                        for suffix in ("", "_upper")
                    },
                }
            )
    out = pd.DataFrame(rows)
    out["qualifies"] = out["holds"] & out["converged"]
    out["chosen"] = _cheapest(out, out["qualifies"])
    out["provisional"] = _cheapest(out, out["holds"] & ~out["differs"])
    return out.sort_values(["core_seconds"], ignore_index=True)


def _blades_of_longest(in_scene: pd.DataFrame, longest: float, keys: list[str]) -> pd.DataFrame:
    """The runs of the blades that the scene's longest bed has: a blade run
    only on shorter beds (the 200 D thick optimum, say) has no answer to be
    compared with, so it is left out of the rule's comparisons, beds and cost
    (not out of `holds`: every run's layer must stay put)."""
    blades = in_scene.loc[in_scene["bed_length"] == longest, keys].drop_duplicates()
    return in_scene.merge(blades, on=keys)


def _most_beds(compared: pd.DataFrame, suffix: str) -> float:
    """The beds a side a scene needs for every blade's COMPARED measures to be
    shown the same as its longest bed's (`_beds_to_same{suffix}`); NaN when
    one of them cannot be, or for the longest bed itself."""
    beds = compared.reindex(columns=[f"{m}_beds_to_same{suffix}" for m in COMPARED]).to_numpy()
    return float(beds.max()) if beds.size and np.isfinite(beds).all() else np.nan


def _cheapest(scenes: pd.DataFrame, allowed: pd.Series) -> pd.Series:
    """True on the cheapest of the `allowed` scenes (by `core_seconds`) alone."""
    out = pd.Series(False, index=scenes.index)
    if allowed.any():
        out[scenes.loc[allowed, "core_seconds"].idxmin()] = True
    return out
