"""The paper's Fig. 6 claims (Haeri 2017, Section 3.2), each answered on the
pipeline's objective (`analysis.objective`) over replicate beds, paired by
bed, with Holm's adjustment over each claim's comparisons
(`snakemake paper_claims`, config `paper_claims`).

A claim is one of three kinds:

- `higher`: each comparison's first blade gives more than its second. It is
  *supported* when every comparison is resolved that way after Holm,
  *contradicted* when one is resolved the other way, else *not resolved*.
- `same`: the blades give the same (the paper finds phi_s independent of
  b_s at n_s = 5). *Supported* when every 95 % interval lies within
  +/- `bound`, *contradicted* when one excludes 0 after Holm.
- `value`: a spreader against the number the paper reports. *Agrees* when
  the 95 % interval of the mean minus the paper's value lies within
  +/- `bound`, *differs* when it excludes 0.

The runs are the scene study's (powderbed.scene_study): the same blade on
the same bed is one run, whichever study asks for it.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

# scipy loads scipy.stats at its first use (its submodules are lazy): the
# Snakefile, and every job that reads this module's names, start ~1 s sooner
import scipy

from powderbed.analysis.sweep import (
    OBJECTIVES,
    SHAPE,
    by_pour,
    check_objective,
    difference,
    holm,
    mean_interval,
)

# [D] the paper's blades in Fig. 6 but the b_s claim's: b_s = 10 D
B_S = 10.0
# n_s of the straight edge (Eq. 6's limit): a plate of the config's thickness
STRAIGHT = np.inf
# [D] a blade's bottom is the part of its head within this of its lowest
# point: what presses the layer at the gap (a rod lies 1 D thick)
FLAT_HEIGHT = 0.5


@dataclass(frozen=True)
class Claim:
    id: str
    figure: str
    says: str  # the paper's words, shortened
    kind: str  # higher | same | value
    # (first, second) blades as (n_s, a_s, b_s); a_s and b_s in D
    pairs: tuple = ()
    # for `value`: the spreader and the paper's number
    spreader: tuple = ()
    paper: float = np.nan


def _blade(n_s: float, a_s: float, b_s: float = B_S) -> tuple:
    return (float(n_s), float(a_s), float(b_s))


EDGE = (STRAIGHT, np.nan, np.nan)  # a_s, b_s: the config's straight edge
OPTIMUM = _blade(5, 100)

PAPER_CLAIMS = (
    Claim(
        "1",
        "Fig. 6b-e",
        "for n_s >= 1 wider profiles (larger a_s) give a larger phi_s",
        "higher",
        pairs=tuple(
            (_blade(n, wide), _blade(n, narrow))
            for n in (1, 5)
            for wide, narrow in ((25, 5), (100, 25))
        ),
    ),
    Claim(
        "2",
        "Fig. 6a",
        "at n_s = 0.5 the dependence on a_s is the opposite: the narrow blade is better",
        "higher",
        pairs=((_blade(0.5, 5), _blade(0.5, 100)),),
    ),
    Claim(
        "3",
        "Fig. 6a-e",
        "phi_s rises with n_s",
        "higher",
        pairs=(
            (_blade(1, 100), _blade(0.5, 100)),
            (_blade(2, 100), _blade(1, 100)),
            (OPTIMUM, _blade(2, 100)),
        ),
    ),
    Claim(
        "4a",
        "Fig. 6e",
        "at n_s = 5 phi_s is practically independent of b_s",
        "same",
        pairs=((_blade(5, 100, 50), OPTIMUM),),
    ),
    Claim(
        "4b",
        "Fig. 6f",
        "n_s = 5 is the optimum: 7.5, 10 and 15 give less",
        "higher",
        pairs=tuple((OPTIMUM, _blade(n, 100)) for n in (7.5, 10, 15)),
    ),
    Claim(
        "5a",
        "Fig. 6",
        "the optimum (n_s 5, a_s 100 D, b_s 10 D) beats the straight edge (0.58 against 0.40)",
        "higher",
        pairs=((OPTIMUM, EDGE),),
    ),
    Claim(
        "5b",
        "Section 3.2",
        "the straight edge gives 0.40 (ref. [1])",
        "value",
        spreader=EDGE,
        paper=0.40,
    ),
    Claim("5c", "Fig. 6e", "the optimum gives 0.58", "value", spreader=OPTIMUM, paper=0.58),
)
CLAIMS = {c.id: c for c in PAPER_CLAIMS}


def chosen_claims(ids: list[str]) -> list[Claim]:
    """The claims of `ids` (config `paper_claims.claims`), refused by name when unknown."""
    unknown = [i for i in ids if i not in CLAIMS]
    if unknown:
        raise ValueError(
            f"paper_claims.claims: {unknown} are not claims of powderbed.claims "
            f"(known: {', '.join(CLAIMS)})"
        )
    return [CLAIMS[i] for i in ids]


def _blades_of(claim: Claim) -> list[tuple]:
    return [b for pair in claim.pairs for b in pair] + ([claim.spreader] if claim.spreader else [])


def claim_blades(ids: list[str], straight_edge: dict, velocity: float) -> pd.DataFrame:
    """Every blade run the claims `ids` need (n_s, a_s, b_s, velocity), once
    each; the straight edge is `straight_edge` (powderbed.config.straight_edge)."""
    rows = {
        _shape(b, straight_edge): None for claim in chosen_claims(ids) for b in _blades_of(claim)
    }
    return pd.DataFrame([[*b, float(velocity)] for b in rows], columns=SHAPE)


def claim_runs(claims: dict, straight_edge: dict) -> pd.DataFrame:
    """Every run of the `paper_claims` section `claims`: each blade of its
    claims on each of its seeds, and each blade of a claim of `more_seeds` on
    that claim's further seeds (beds added where the first left the claim
    unresolved); a row per run (seed, n_s, a_s, b_s, velocity), once each."""
    velocity = claims["velocity"]
    runs = [
        claim_blades(claims["claims"], straight_edge, velocity).assign(seed=seed)
        for seed in claims["seeds"]
    ]
    runs += [
        claim_blades([claim], straight_edge, velocity).assign(seed=seed)
        for claim, seeds in claims.get("more_seeds", {}).items()
        for seed in seeds
    ]
    table = pd.concat(runs, ignore_index=True).drop_duplicates(ignore_index=True)
    return table[["seed", *SHAPE]]


def claim_seeds(claims: dict) -> list[int]:
    """Every bed the `paper_claims` section `claims` runs on."""
    more = [s for seeds in claims.get("more_seeds", {}).values() for s in seeds]
    return list(dict.fromkeys([*claims["seeds"], *more]))


def _shape(blade: tuple, straight_edge: dict) -> tuple:
    if np.isinf(blade[0]):
        return (STRAIGHT, float(straight_edge["a_s"]), float(straight_edge["b_s"]))
    return blade


def blade_name(blade: tuple) -> str:
    n_s, a_s, b_s = blade
    if np.isinf(n_s):
        return "straight edge"
    return f"n_s {n_s:g}, a_s {a_s:g} D, b_s {b_s:g} D"


def flat_length(n_s: float, a_s: float, b_s: float, height: float = FLAT_HEIGHT) -> float:
    """The length (in a_s's unit) of the blade's bottom: where Eq. 6's head
    lies within `height` of its lowest point, b_s (1 - (1 - |y / a_s|^n_s)^(1/n_s))
    <= height, i.e. |y| <= a_s (1 - (1 - height / b_s)^n_s)^(1/n_s); the whole
    thickness 2 a_s for the straight edge and wherever height >= b_s."""
    if np.isinf(n_s) or height >= b_s:
        return 2.0 * a_s
    return float(2.0 * a_s * (1.0 - (1.0 - height / b_s) ** n_s) ** (1.0 / n_s))


def _runs_of(table: pd.DataFrame, shape: tuple, velocity: float) -> pd.DataFrame:
    keys = [*shape, velocity]
    return table[np.isclose(table[SHAPE].to_numpy(float), keys, equal_nan=False).all(axis=1)]


def _interval_text(d: float, lo: float, hi: float) -> str:
    if not np.isfinite(d):
        return "not run"
    return f"{d:+.3f} [{lo:+.3f}, {hi:+.3f}]" if np.isfinite(lo) else f"{d:+.3f} [no interval]"


def answer_claims(
    table: pd.DataFrame,
    ids: list[str],
    *,
    objective: str,
    straight_edge: dict,
    velocity: float,
    bound: float,
    box_length: float,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The claims `ids` answered on the analysed runs `table` (a row per run:
    SHAPE, `seed` and the measures; runs pair by the pour they spread,
    `by_pour`): a row per claim (its verdict, the beds
    measured, each comparison as text) and a row per comparison (its first
    and second blade, the objective's paired difference with its 95 %
    interval, p and Holm's p over the claim, the box's phi_s difference
    beside it, each blade's mean, and how far each blade's bottom
    (`flat_length`, in D) runs over the box of `box_length` D at once)."""
    check_objective(objective, table)
    table = by_pour(table)
    claims, contrasts = [], []
    for claim in chosen_claims(ids):
        rows = (
            [_value_row(claim, table, objective, straight_edge, velocity, bound)]
            if claim.kind == "value"
            else [
                _pair_row(
                    claim, first, second, table, objective, straight_edge, velocity, box_length
                )
                for first, second in claim.pairs
            ]
        )
        holm_p = holm([r["p"] for r in rows])
        for r, p in zip(rows, holm_p):
            r["holm_p"] = p
        contrasts += rows
        claims.append(_verdict(claim, rows, objective, bound))
    return pd.DataFrame(claims), pd.DataFrame(contrasts)


def _pair_row(claim, first, second, table, objective, straight_edge, velocity, box_length) -> dict:
    a, b = _shape(first, straight_edge), _shape(second, straight_edge)
    runs_a, runs_b = _runs_of(table, a, velocity), _runs_of(table, b, velocity)
    d = difference(runs_a.set_index("seed")[objective], runs_b.set_index("seed")[objective])
    box = difference(runs_a.set_index("seed")["phi_s"], runs_b.set_index("seed")["phi_s"])
    row = {"claim": claim.id, "first": blade_name(a), "second": blade_name(b)}
    for name, shape, runs in (("first", a, runs_a), ("second", b, runs_b)):
        flat = flat_length(*shape)
        row |= {
            f"{name}_{objective}": mean_interval(runs[objective])["mean"],
            f"{name}_beds": int(runs[objective].notna().sum()),
            f"{name}_flat_length": flat,
            f"{name}_flat_over_box": flat / box_length,
        }
    return row | {
        "objective": objective,
        "difference": d["difference"],
        "lo": d["lo"],
        "hi": d["hi"],
        "p": d["p"],
        "pairs": d["pairs"],
        "beds": ", ".join(str(s) for s in sorted(set(runs_a["seed"]) & set(runs_b["seed"]))),
        "phi_s_difference": box["difference"],
        "phi_s_lo": box["lo"],
        "phi_s_hi": box["hi"],
    }


def _value_row(claim, table, objective, straight_edge, velocity, bound) -> dict:
    shape = _shape(claim.spreader, straight_edge)
    runs = _runs_of(table, shape, velocity)
    m = mean_interval(runs[objective])
    return {
        "claim": claim.id,
        "first": blade_name(shape),
        "second": f"the paper's {claim.paper:.2f}",
        f"first_{objective}": m["mean"],
        "first_beds": m["n"],
        "objective": objective,
        "difference": m["mean"] - claim.paper,
        "lo": m["mean"] - claim.paper - m["ci95"],
        "hi": m["mean"] - claim.paper + m["ci95"],
        # two-sided p of the mean being the paper's value (Student's t)
        "p": _one_sample_p(runs[objective], claim.paper),
        "pairs": 0,
        "beds": ", ".join(str(s) for s in sorted(runs.loc[runs[objective].notna(), "seed"])),
        "phi_s_difference": mean_interval(runs["phi_s"])["mean"] - claim.paper,
    }


def _one_sample_p(values: pd.Series, value: float) -> float:
    x = values.dropna().to_numpy(float)
    return float(scipy.stats.ttest_1samp(x, value).pvalue) if len(x) >= 2 else np.nan


def _beds(row: dict) -> int:
    """The beds a comparison stands on: its pairs, or a value claim's beds."""
    return int(row["pairs"]) if row["pairs"] else int(row["first_beds"])


def _verdict(claim: Claim, rows: list[dict], objective: str, bound: float) -> dict:
    lo = np.array([r["lo"] for r in rows], float)
    hi = np.array([r["hi"] for r in rows], float)
    resolved = np.array([r["holm_p"] < 0.05 for r in rows])
    positive = np.array([r["difference"] > 0 for r in rows])
    measured = np.isfinite(lo).all()
    if claim.kind == "higher":
        if (resolved & ~positive).any():
            verdict = "contradicted"
        elif measured and (resolved & positive).all():
            verdict = "supported"
        else:
            verdict = "not resolved"
    else:
        within = measured and bool(((lo >= -bound) & (hi <= bound)).all())
        if within:
            verdict = "supported" if claim.kind == "same" else "agrees"
        elif resolved.any():
            verdict = "contradicted" if claim.kind == "same" else "differs"
        else:
            verdict = "not resolved"
    return {
        "claim": claim.id,
        "figure": claim.figure,
        "says": claim.says,
        "measure": OBJECTIVES[objective],
        "comparisons": "; ".join(
            f"{r['first']} - {r['second']}: {_interval_text(r['difference'], r['lo'], r['hi'])}"
            + (f" on {_beds(r)} beds, Holm p {r['holm_p']:.3f}" if np.isfinite(r["holm_p"]) else "")
            for r in rows
        ),
        "beds": " | ".join(sorted({r["beds"] for r in rows})),
        "verdict": verdict,
    }
