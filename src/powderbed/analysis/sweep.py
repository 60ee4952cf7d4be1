"""Spreading runs summed up over their replicate beds (seeds), with the
intervals every comparison carries: each blade of the rod sweep against the
straight edge and against the best blade, and the optimum (Fig. 6); each
(spreader, V) of the grain study (Fig. 11).

A phi_s from one bed over a few dozen bodies carries about +/- 0.02, as much
as the differences between blades; so a difference is reported with its 95 %
interval (Student's t over the beds; Welch's for a difference of two means),
and a blade is "distinguishable" from another only when that interval
excludes zero.

Every blade runs on the same beds, so differences are paired by bed (the
interval of the per-bed differences), the analysis the design calls for: it is
valid whatever the runs on one bed share (how many bodies were poured, how high
the bed lies), and narrower than Welch's interval when they share enough to
outweigh the degrees of freedom pairing costs (two to Welch's four, with three
beds). On the main job it was the narrower one in 5 of 7 comparisons (the box
1.0 D below the surface) and the wider in 4 of 5 (the box at 1.5 D): three beds
cannot tell how much a bed's runs share (docs/results.md). `difference(...,
paired=False)` gives Welch's interval; blades without two common beds get it.

A bed whose measure is NaN (analyse_bed: no body lies wholly in the box) is
left out of that measure's mean and interval, never silently: every table
counts the beds each measure was taken on (`beds_<measure>`), names the rest
with why (`missing_<measure>`, from the run's `<measure>_missing`) and warns,
and a paired difference counts its pairs.
"""

import math
import warnings
from contextlib import contextmanager

import numpy as np
import pandas as pd

# scipy loads scipy.stats at its first use (its submodules are lazy): the
# Snakefile, and every job that reads this module's names, start ~1 s sooner
import scipy

# phi_s of a straight-edge blade for this rod mix in the paper: the
# number-weighted mean of the mono-sized beds of its ref. [1] (Section 3.2)
PAPER_STRAIGHT_EDGE_PHI = 0.4
CONFIDENCE = 0.95
# the two-sided interval's quantile of Student's t
QUANTILE = 0.5 + CONFIDENCE / 2

SHAPE = ["n_s", "a_s", "b_s", "velocity"]
# what the summary gives each blade over its beds: the box's phi_s (the
# layer's interior packing), the paper's box read literally (its top at the
# gap), the roughness, the layer packing by the gap and by the mean surface
# height, the layer's solid height and mass per unit area, its bare share,
# the layer measures again over the whole bed less its ends (`_bed`), and
# how far the bottom layer slid along the floor (docs/model.md defines each)
MEASURES = (
    "phi_s",
    "phi_s_lifted",
    "phi_s_gap",
    "epsilon",
    "phi_layer_gap",
    "phi_layer_surface",
    "layer_solid_height",
    "layer_mass",
    "bare_fraction",
    "phi_s_gap_bed",
    "phi_layer_gap_bed",
    "layer_mass_bed",
    "bare_fraction_bed",
    "n_overflow",
    "floor_slip",
    # measured on runs with frames (powderbed.analysis.heap)
    "heap_height",
    "slip_ahead",
)
# the measures a spreader can be ranked by (`analysis.objective`), each with
# the name figures and tables give it: packing fractions, each better the
# higher it is (the mass per unit area ranks as phi_layer_gap does: it is
# that times the gap and the density)
OBJECTIVES = {
    "phi_s": "phi_s, the box's interior packing",
    "phi_s_lifted": "phi_s of the box above the bottom layer",
    "phi_s_gap": "phi_s_gap, the paper's box (top at the gap)",
    "phi_s_gap_bed": "phi_s_gap over the whole bed",
    "phi_layer_gap": "phi_layer_gap, the deposited packing (by the gap)",
    "phi_layer_gap_bed": "phi_layer_gap over the whole bed",
}
# the 95 % half-width of phi_s a blade should be known to (issue 16's target):
# the summary says how many beds its measured spread needs for it
TARGET_HALF_WIDTH = 0.01


def mean_interval(values) -> dict:
    """Mean, standard error, count and the half-width of the 95 % interval
    of the mean of `values` (NaNs dropped; scipy's one-sample t interval);
    no interval (NaN) below two."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    mean = float(x.mean()) if n else math.nan
    if n < 2:
        return {"mean": mean, "se": math.nan, "n": n, "ci95": math.nan}
    se = float(scipy.stats.sem(x))
    if se == 0:  # identical values: scipy's t is undefined, the interval is the value
        return {"mean": mean, "se": 0.0, "n": n, "ci95": 0.0}
    with _near_ties():
        low, high = scipy.stats.ttest_1samp(x, mean).confidence_interval(CONFIDENCE)
    return {"mean": mean, "se": se, "n": n, "ci95": float(high - low) / 2}


# the reason a bed's measure is NaN when its run does not record one
NO_REASON = "no reason recorded"


def missing_beds(runs: pd.DataFrame, column: str, what: str) -> str:
    """The beds (runs, by `seed`) of `runs` without a finite `column`, each
    named with why (the run's `{column}_missing`, which analyse_bed writes),
    "; "-joined ("" when every bed was measured); and a warning that names
    them and `what` they are runs of (a blade, a setting)."""
    gone = runs[~np.isfinite(runs[column].to_numpy(float))]
    if gone.empty:
        return ""
    reasons = gone.get(f"{column}_missing", pd.Series(NO_REASON, gone.index))
    named = "; ".join(
        f"seed {seed if isinstance(seed, str) else int(seed)} "
        f"({reason if isinstance(reason, str) and reason else NO_REASON})"
        for seed, reason in zip(gone["seed"], reasons)
    )
    warnings.warn(
        f"{what}: {column} measured on {len(runs) - len(gone)} of {len(runs)} beds; its mean "
        f"and interval leave out {named}",
        stacklevel=2,
    )
    return named


def by_pour(table: pd.DataFrame) -> pd.DataFrame:
    """`table` with each run's `seed` naming the pour it spread, the unit
    runs pair by: the seed alone where the run recorded no `bed_digest`
    (powderbed.analysis.bed; the record's runs before it, each seed one
    pour), else the seed and the digest's first six digits."""
    if "bed_digest" not in table or not pd.api.types.is_numeric_dtype(table["seed"]):
        return table  # no pours recorded, or named already
    digest = table["bed_digest"]
    known = digest.notna() & (digest.astype(str) != "")
    seeds = table["seed"].astype(int).astype(str)
    labelled = seeds.where(~known, seeds + "/" + digest.astype(str).str[:6])
    return table.assign(seed=labelled if known.any() else table["seed"])


def beds_needed(sd: float, half_width: float = TARGET_HALF_WIDTH, most: int = 1000) -> float:
    """The fewest beds whose 95 % interval of the mean has at most
    `half_width` for replicates of standard deviation `sd` (Student t);
    NaN when `sd` is unknown or more than `most` would be needed."""
    if not np.isfinite(sd):
        return math.nan
    n = np.arange(2, most + 1)
    return _fewest(n, scipy.stats.t.ppf(QUANTILE, n - 1) * sd / np.sqrt(n) <= half_width)


def _fewest(n: np.ndarray, enough: np.ndarray) -> float:
    """The first of the counts `n` that is `enough`, NaN if none is (the
    counts are tried at once: one t quantile call for all of them, not one
    each, which the summaries and the optimum paid hundreds of times)."""
    return float(n[enough][0]) if enough.any() else math.nan


def beds_to_bound(
    difference: float, sd_a: float, sd_b: float, bound: float, most: int = 1000
) -> float:
    """The fewest beds a side at which Welch's 95 % interval of a difference
    of means lies within +/- `bound`, if the difference is `difference` and
    the two sides' replicates spread by `sd_a` and `sd_b`: what two scenes
    need to show that they agree. NaN when a spread is unknown, when
    |`difference`| >= `bound` (no number of beds shows it), or when more than
    `most` would be needed."""
    if not (np.isfinite(sd_a) and np.isfinite(sd_b) and abs(difference) < bound):
        return math.nan
    va, vb = sd_a**2, sd_b**2
    n = np.arange(2, most + 1)
    # Welch's degrees of freedom with n beds a side
    dof = (va + vb) ** 2 * (n - 1) / (va**2 + vb**2) if va + vb > 0 else 2.0 * (n - 1)
    reach = abs(difference) + scipy.stats.t.ppf(QUANTILE, dof) * np.sqrt((va + vb) / n)
    return _fewest(n, reach <= bound)


def difference(a: pd.Series, b: pd.Series, paired: bool = True) -> dict:
    """a - b of two runs' measure, each indexed by seed: paired by bed when
    they share two beds or more (module docstring; scipy's `ttest_rel`),
    else (or not `paired`) Welch's interval (`ttest_ind(equal_var=False)`);
    `lo`, `hi` the 95 % interval (NaN when there is none), `se` and `dof`
    its standard error and degrees of freedom, `p` the two-sided p-value of
    no difference, `sd` the spread of the per-bed differences (NaN for
    Welch's), `pairing` which, `pairs` the beds paired (0 for Welch's)."""
    a, b = a.dropna(), b.dropna()
    shared = a.index.intersection(b.index)
    sd, result, tied = math.nan, None, False
    if paired and len(shared) >= 2:
        d = a[shared] - b[shared]
        mean, n, pairing, pairs = float(d.mean()), len(d), "paired by bed", len(d)
        sd = float(d.std(ddof=1))
        tied = sd == 0
        if not tied:
            with _near_ties():
                result = scipy.stats.ttest_rel(a[shared], b[shared])
    else:
        mean = float(a.mean() - b.mean()) if len(a) and len(b) else math.nan
        n, pairing, pairs = min(len(a), len(b)), "unpaired (Welch)", 0
        if len(a) >= 2 and len(b) >= 2:
            tied = a.std(ddof=1) == 0 and b.std(ddof=1) == 0
            if not tied:
                with _near_ties():
                    result = scipy.stats.ttest_ind(a, b, equal_var=False)
    lo = hi = se = dof = p = math.nan
    if result is not None:
        lo, hi = (float(v) for v in result.confidence_interval(CONFIDENCE))
        dof, p = float(result.df), float(result.pvalue)
        se = (hi - lo) / 2 / float(scipy.stats.t.ppf(QUANTILE, dof))
    elif tied:
        # every bed gives the same: scipy's t is undefined (it warns of
        # catastrophic cancellation), the interval is the difference itself
        lo = hi = mean
        se, dof, p = 0.0, float(n - 1), (0.0 if mean != 0 else 1.0)
    return {
        "difference": mean,
        "lo": lo,
        "hi": hi,
        "se": se,
        "dof": dof,
        "p": p,
        "sd": sd,
        "n": n,
        "pairs": pairs,
        "pairing": pairing,
    }


@contextmanager
def _near_ties():
    """Beds that give nearly the same value: scipy warns that its moments
    lose precision, yet its interval is the beds' own (a few ulps wide)."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "Precision loss occurred", RuntimeWarning)
        yield


def holm(p_values) -> np.ndarray:
    """Holm's step-down adjustment of a family of p-values (NaNs kept out of
    the family): a comparison is resolved at 5 % for the family when its
    adjusted p is below 0.05."""
    p = np.asarray(p_values, dtype=float)
    out = np.full(len(p), np.nan)
    known = np.flatnonzero(np.isfinite(p))
    order = known[np.argsort(p[known])]
    m = len(order)
    adjusted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out[order] = adjusted
    return out


def simultaneous_interval(d: dict, family: int) -> tuple[float, float]:
    """The 95 % interval of difference `d` that holds jointly with the other
    `family` - 1 of its family (Bonferroni: each at 1 - 0.05 / family)."""
    if not np.isfinite(d["se"]):
        return math.nan, math.nan
    half = float(scipy.stats.t.ppf(1 - (1 - CONFIDENCE) / (2 * family), d["dof"]) * d["se"])
    return d["difference"] - half, d["difference"] + half


def upper_sd(sd: float, n: int) -> float:
    """The one-sided 95 % upper confidence bound of a standard deviation `sd`
    measured on `n` beds (chi-square): three beds' sd may be a sixth of the
    truth, so the beds a result needs are counted from this bound."""
    if not np.isfinite(sd) or n < 2:
        return math.nan
    return float(sd * math.sqrt((n - 1) / scipy.stats.chi2.ppf(1 - CONFIDENCE, n - 1)))


def distinguishable(d: dict) -> bool:
    """Whether a difference's 95 % interval excludes zero (False without one)."""
    return bool(np.isfinite(d["lo"]) and (d["lo"] > 0 or d["hi"] < 0))


def _by_seed(table: pd.DataFrame, blade: tuple, column: str) -> pd.Series:
    rows = table[(table[SHAPE] == list(blade)).all(axis=1)]
    return rows.set_index("seed")[column]


def check_objective(objective: str, table: pd.DataFrame | None = None) -> None:
    """Refuse an objective that is not one of OBJECTIVES, or that `table`'s
    runs do not record (runs analysed before the measure existed)."""
    if objective not in OBJECTIVES:
        raise ValueError(
            f"analysis.objective: {objective!r} is not a measure spreaders are ranked by; "
            f"choose one of {', '.join(OBJECTIVES)}"
        )
    if table is not None and objective not in table:
        raise ValueError(
            f"analysis.objective: the runs record no {objective!r} (analysed before it was "
            "measured): analyse them again"
        )


def blade_summary(
    table: pd.DataFrame, *, objective: str, study: str = "the rod sweep"
) -> pd.DataFrame:
    """One row per blade of the rod sweep (the rods' rows of the spreading
    table): each of MEASURES as mean, standard error and 95 % half-width
    over its beds, the beds it was measured on and those it was not, named
    with why (missing_beds; the warnings name the blade and `study`); the
    runs, the beds the spread of the `objective` (one of OBJECTIVES, named in
    the `objective` column) needs for a half-width of TARGET_HALF_WIDTH (at
    the measured spread, and at its 95 % upper bound: `_upper`), the bodies
    measured (in the box, in the layer); and, for each sweep blade, its
    objective minus the straight edge's at the same V (`vs_straight_edge`)
    and minus the best blade's (`vs_best`), with their 95 % intervals,
    pairing and pairs, and each family adjusted for the comparisons made
    (`_adjust`: Holm, Bonferroni's joint intervals, beds needed at the upper
    bound of the spread). The best blade is the argmax of the same means its
    intervals come from: only the adjusted figures bound that selection."""
    check_objective(objective, table)
    rows = []
    for blade, runs in table.groupby(SHAPE):
        # the straight edge is Eq. 6's n_s -> infinity (powderbed.config.blade_runs)
        row = {
            **dict(zip(SHAPE, blade)),
            "straight_edge": bool(np.isinf(blade[0])),
            "objective": objective,
        }
        # runs: the beds it ran on; beds: those whose layer held a measured objective
        row["runs"] = len(runs)
        row["beds"] = int(runs[objective].notna().sum())
        for column in MEASURES:
            if column in runs:
                m = mean_interval(runs[column])
                row.update({f"{column}_{k}": m[k] for k in ("mean", "se", "ci95")})
                row[f"beds_{column}"] = m["n"]
                row[f"missing_{column}"] = missing_beds(runs, column, f"{study}, {_name(blade)}")
        sd = row[f"{objective}_se"] * math.sqrt(row["beds"])
        row["objective_beds_needed"] = beds_needed(sd)
        row["objective_beds_needed_upper"] = beds_needed(upper_sd(sd, row["beds"]))
        for column in ("n_bodies", "n_bodies_layer"):
            row[f"{column}_mean"] = float(runs[column].mean()) if column in runs else np.nan
        rows.append(row)
    summary = pd.DataFrame(rows)
    sweep = summary[~summary["straight_edge"]]
    ranked = f"{objective}_mean"
    best = sweep.loc[sweep[ranked].idxmax()] if sweep[ranked].notna().any() else None
    for k, row in summary.iterrows():
        if row["straight_edge"]:
            continue
        blade = tuple(row[SHAPE])
        edge = summary[summary["straight_edge"] & (summary["velocity"] == row["velocity"])]
        mine = _by_seed(table, blade, objective)
        if len(edge):
            d = difference(mine, _by_seed(table, tuple(edge.iloc[0][SHAPE]), objective))
            _put(summary, k, "vs_straight_edge", d)
        if best is not None and tuple(best[SHAPE]) != blade:
            d = difference(mine, _by_seed(table, tuple(best[SHAPE]), objective))
            _put(summary, k, "vs_best", d)
    for name in ("vs_straight_edge", "vs_best"):
        _adjust(summary, name)
    # counts, with none where a row has no such comparison (the straight edge, the best)
    pairs = [c for c in summary if c.endswith("_pairs")]
    summary[pairs] = summary[pairs].astype("Int64")
    return summary


def _name(blade: tuple) -> str:
    n_s, a_s, b_s, velocity = blade
    if np.isinf(n_s):
        return f"the straight edge ({2 * a_s:g} D thick) at V = {velocity:g} m/s"
    return f"the blade n_s = {n_s:g}, a_s = {a_s:g} D, b_s = {b_s:g} D at V = {velocity:g} m/s"


def _put(summary: pd.DataFrame, k, name: str, d: dict) -> None:
    """Row k's columns {name} (the difference of the objective), {name}_lo,
    _hi, _p, _se, _dof, _sd, _pairing and _pairs."""
    summary.loc[k, name] = d["difference"]
    for key in ("lo", "hi", "p", "se", "dof", "sd", "pairing", "pairs"):
        summary.loc[k, f"{name}_{key}"] = d[key]


def _adjust(summary: pd.DataFrame, name: str) -> None:
    """The family of comparisons `name` (every row that has one) adjusted for
    their number: Holm's p (`{name}_holm_p`, and `{name}_resolved` below
    0.05), Bonferroni's simultaneous 95 % interval (`_joint_lo`,
    `_joint_hi`), and the beds a half-width of TARGET_HALF_WIDTH needs at the
    95 % upper bound of the per-bed differences' spread (`{name}_beds_needed`)."""
    if f"{name}_p" not in summary:
        return
    p = summary[f"{name}_p"]
    family = int(p.notna().sum())
    summary[f"{name}_holm_p"] = holm(p)
    summary[f"{name}_resolved"] = summary[f"{name}_holm_p"] < 0.05
    joint = [
        simultaneous_interval(
            {"difference": r[name], "se": r[f"{name}_se"], "dof": r[f"{name}_dof"]}, family
        )
        if np.isfinite(r[f"{name}_p"])
        else (math.nan, math.nan)
        for _, r in summary.iterrows()
    ]
    summary[f"{name}_joint_lo"] = [lo for lo, _ in joint]
    summary[f"{name}_joint_hi"] = [hi for _, hi in joint]
    summary[f"{name}_beds_needed"] = [
        beds_needed(upper_sd(r[f"{name}_sd"], int(r[f"{name}_pairs"])))
        if np.isfinite(r[f"{name}_sd"])
        else math.nan
        for _, r in summary.iterrows()
    ]


def optimum(table: pd.DataFrame, *, objective: str) -> dict:
    """The sweep blade of the highest mean `objective` (the straight edge is
    the baseline, not a candidate): its objective with its interval, and the
    box's phi_s beside it; whether it is distinguishable from the runner-up;
    the straight edge measured at its V, and the difference to it."""
    summary = blade_summary(table, objective=objective)
    ranked_by = f"{objective}_mean"
    sweep = summary[~summary["straight_edge"]].dropna(subset=[ranked_by])
    if sweep.empty:
        raise ValueError(f"the sweep has no run with a measured {objective}")
    ranked = sweep.sort_values(ranked_by, ascending=False)
    best = ranked.iloc[0]
    blade = tuple(best[SHAPE])
    result = {
        **{k: float(best[k]) for k in SHAPE},
        "objective": objective,
        objective: float(best[ranked_by]),
        f"{objective}_ci95": _number(best[f"{objective}_ci95"]),
        # the box's phi_s stays beside the objective
        "phi_s": _number(best["phi_s_mean"]),
        "phi_s_ci95": _number(best["phi_s_ci95"]),
        "epsilon": float(best["epsilon_mean"]),
        "replicates": int(best["beds"]),
        "runs": int(best["runs"]),
        f"missing_{objective}": best[f"missing_{objective}"],
        "blades_compared": len(sweep),
        "paper_straight_edge_phi_s": PAPER_STRAIGHT_EDGE_PHI,
    }
    if len(ranked) > 1:
        second = ranked.iloc[1]
        d = difference(
            _by_seed(table, blade, objective), _by_seed(table, tuple(second[SHAPE]), objective)
        )
        result["runner_up"] = {k: float(second[k]) for k in SHAPE} | {
            objective: float(second[ranked_by]),
            "difference": _interval(d),
            "distinguishable": distinguishable(d),
            # the best was picked by these means: against every other blade
            # (Holm over the family vs the best), the runner-up's p
            "holm_p": _number(second.get("vs_best_holm_p", math.nan)),
        }
        result["distinguishable_from_runner_up"] = distinguishable(d)
    edge = summary[summary["straight_edge"] & (summary["velocity"] == best["velocity"])]
    if len(edge):
        e = edge.iloc[0]
        d = difference(
            _by_seed(table, blade, objective), _by_seed(table, tuple(e[SHAPE]), objective)
        )
        result["straight_edge"] = {
            "thickness": 2.0 * float(e["a_s"]),
            objective: _number(e[ranked_by]),
            f"{objective}_ci95": _number(e[f"{objective}_ci95"]),
            "phi_s": _number(e["phi_s_mean"]),
            "replicates": int(e["beds"]),
            f"missing_{objective}": e[f"missing_{objective}"],
            "difference": _interval(d),
            "distinguishable": distinguishable(d),
            # adjusted for every blade compared with the straight edge
            "difference_joint_ci95": [
                _number(best["vs_straight_edge_joint_lo"]),
                _number(best["vs_straight_edge_joint_hi"]),
            ],
            "holm_p": _number(best["vs_straight_edge_holm_p"]),
            "beds_needed_upper": _number(best["vs_straight_edge_beds_needed"]),
        }
    return result


def _interval(d: dict) -> dict:
    return {
        "mean": _number(d["difference"]),
        "ci95": [_number(d["lo"]), _number(d["hi"])],
        "pairing": d["pairing"],
        "beds": int(d["n"]),
        "pairs": int(d["pairs"]),
    }


def _number(x) -> float | None:
    """JSON has no NaN: a missing interval is null."""
    return None if x is None or not np.isfinite(x) else float(x)


def replicate_stats(table: pd.DataFrame, measures: tuple = ("phi_s", "epsilon")) -> pd.DataFrame:
    """Mean, standard deviation, count (the beds measured) and 95 %
    half-width of each of `measures` over the replicates (seeds) of each
    (spreader, V) point of the grain study, and the beds missing, named with
    why (missing_beds)."""
    grains = table[table["mix"] == "grains"]
    if grains.empty:
        raise ValueError("the spreading table holds no grain-study run (mix == 'grains')")
    groups = grains.groupby(["spreader", "velocity"])
    out = groups[list(measures)].agg(["mean", "std", "count"])
    for column in measures:
        out[(column, "ci95")] = groups[column].apply(lambda x: mean_interval(x)["ci95"])
        out[(column, "missing")] = [
            missing_beds(runs, column, f"the grain study, the {spreader} at V = {v:g} m/s")
            for (spreader, v), runs in groups
        ]
    return out.sort_index(axis=1)
