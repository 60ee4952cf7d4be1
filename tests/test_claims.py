"""The paper's Fig. 6 claims (powderbed.claims) answered on synthetic runs
whose answer is known, and the blade's bottom (Eq. 6)."""

import numpy as np
import pandas as pd
import pytest

from powderbed.claims import (
    CLAIMS,
    answer_claims,
    chosen_claims,
    claim_blades,
    claim_runs,
    claim_seeds,
    flat_length,
)
from powderbed.spreaders.blade import superellipse_z

EDGE = {"n_s": np.inf, "a_s": 1.0, "b_s": 1.0}
SEEDS = (101, 102, 103)


def _runs(values: dict, noise: float = 0.0, seed: int = 0) -> pd.DataFrame:
    """A run of each blade (n_s, a_s, b_s) on each bed, the objective
    `phi_layer_gap` its value plus a bed effect of 0.03 shared by every
    blade of the bed and run noise `noise`; the box's phi_s 0.58 flat."""
    rng = np.random.default_rng(seed)
    bed = dict(zip(SEEDS, 0.03 * rng.standard_normal(len(SEEDS))))
    rows = [
        {
            "n_s": n_s,
            "a_s": a_s,
            "b_s": b_s,
            "velocity": 0.1,
            "seed": s,
            "phi_layer_gap": value + bed[s] + noise * rng.standard_normal(),
            "phi_s": 0.58,
        }
        for (n_s, a_s, b_s), value in values.items()
        for s in SEEDS
    ]
    return pd.DataFrame(rows)


def _answer(runs: pd.DataFrame, ids: list[str], bound: float = 0.01):
    return answer_claims(
        runs,
        ids,
        objective="phi_layer_gap",
        straight_edge=EDGE,
        velocity=0.1,
        bound=bound,
        box_length=15.0,
    )


def _claim_1(step: float) -> dict:
    """Claim 1's blades, each wider one `step` above the narrower."""
    return {
        (n, a, 10.0): 0.45 + step * k + (0.02 if n == 5 else 0.0)
        for n in (1.0, 5.0)
        for k, a in enumerate((5.0, 25.0, 100.0))
    }


def test_the_claims_of_the_issue_are_ten_spreaders():
    blades = claim_blades(["1", "2", "3", "5a", "5b", "5c"], EDGE, 0.1)
    assert len(blades) == 10 and blades.duplicated().sum() == 0
    assert np.isinf(blades["n_s"]).sum() == 1
    assert set(blades.loc[blades["a_s"] == 100.0, "n_s"]) == {0.5, 1.0, 2.0, 5.0}


def test_a_claim_s_further_seeds_run_its_blades_only():
    """Claim 1's six blades on two more beds; the other claims' four on the
    first three only; no run twice."""
    claims = {
        "claims": ["1", "2", "3", "5a", "5b", "5c"],
        "seeds": [101, 102, 103],
        "more_seeds": {"1": [104, 105]},
        "velocity": 0.1,
    }
    runs = claim_runs(claims, EDGE)
    per_seed = runs.groupby("seed").size()
    assert per_seed.to_dict() == {101: 10, 102: 10, 103: 10, 104: 6, 105: 6}
    assert not runs.duplicated().any()
    on_104 = runs[runs["seed"] == 104]
    assert set(zip(on_104["n_s"], on_104["a_s"])) == {
        (n, a) for n in (1.0, 5.0) for a in (5.0, 25.0, 100.0)
    }
    assert claim_seeds(claims) == [101, 102, 103, 104, 105]
    assert len(claim_runs({**claims, "more_seeds": {}}, EDGE)) == 30


def test_an_unknown_claim_is_refused_by_name():
    with pytest.raises(ValueError, match=r"\['6'\] are not claims"):
        chosen_claims(["1", "6"])


def test_a_wider_blade_ahead_on_every_bed_supports_claim_1():
    """+0.03 from each a_s to the next on every bed, the beds' own spread
    0.03: paired by bed every comparison is resolved after Holm."""
    claims, contrasts = _answer(_runs(_claim_1(0.03), noise=0.002), ["1"])
    assert claims.loc[0, "verdict"] == "supported"
    assert len(contrasts) == 4 and (contrasts["holm_p"] < 0.05).all()
    assert contrasts["difference"].to_numpy() == pytest.approx(0.03, abs=0.005)
    assert (contrasts["beds"] == "101, 102, 103").all()
    # Holm over the claim's four: never below the single p
    assert (contrasts["holm_p"] >= contrasts["p"]).all()


def test_a_narrower_blade_ahead_contradicts_claim_1_and_noise_resolves_nothing():
    claims, _ = _answer(_runs(_claim_1(-0.03), noise=0.002), ["1"])
    assert claims.loc[0, "verdict"] == "contradicted"
    claims, contrasts = _answer(_runs(_claim_1(0.005), noise=0.03, seed=4), ["1"])
    assert claims.loc[0, "verdict"] == "not resolved"
    # the objective's difference and the box's phi_s beside it (flat here)
    assert (contrasts["phi_s_difference"] == 0.0).all()


def test_a_value_claim_agrees_only_inside_the_bound():
    close = _runs({(np.inf, 1.0, 1.0): 0.40}, noise=0.0)
    close["phi_layer_gap"] = 0.40 + np.array([-0.001, 0.0, 0.001])
    claims, contrasts = _answer(close, ["5b"])
    assert claims.loc[0, "verdict"] == "agrees"
    assert contrasts.loc[0, "lo"] > -0.01 and contrasts.loc[0, "hi"] < 0.01
    claims, contrasts = _answer(_runs({(np.inf, 1.0, 1.0): 0.45}, noise=0.001), ["5b"])
    # the beds' spread of 0.03 with three beds: an interval far wider than 0.01
    assert contrasts.loc[0, "difference"] == pytest.approx(0.05, abs=0.04)
    assert claims.loc[0, "verdict"] in ("differs", "not resolved")
    far = _runs({(np.inf, 1.0, 1.0): 0.40}, noise=0.0)
    far["phi_layer_gap"] = 0.50 + np.array([-0.001, 0.0, 0.001])
    assert _answer(far, ["5b"])[0].loc[0, "verdict"] == "differs"


def test_no_dependence_is_supported_only_by_an_interval_inside_the_bound():
    same = {(5.0, 100.0, 50.0): 0.55, (5.0, 100.0, 10.0): 0.55}
    claims, _ = _answer(_runs(same, noise=0.0005), ["4a"])
    assert claims.loc[0, "verdict"] == "supported"
    claims, _ = _answer(_runs(same, noise=0.02, seed=1), ["4a"])
    assert claims.loc[0, "verdict"] == "not resolved"
    apart = {(5.0, 100.0, 50.0): 0.50, (5.0, 100.0, 10.0): 0.55}
    claims, _ = _answer(_runs(apart, noise=0.0005), ["4a"])
    assert claims.loc[0, "verdict"] == "contradicted"


def test_a_claim_without_its_runs_is_not_resolved_and_says_so():
    claims, contrasts = _answer(_runs(_claim_1(0.03))[lambda t: t["a_s"] != 100.0], ["1"])
    assert claims.loc[0, "verdict"] == "not resolved"
    assert "not run" in claims.loc[0, "comparisons"]


def test_the_blades_bottom_is_where_eq_6_lies_within_its_height_of_the_lowest_point():
    """Against Eq. 6 sampled finely: the head within 0.5 D of its lowest
    point; the straight edge's whole plate; a linear head's 2 a h / b."""
    for n_s, a_s, b_s in ((5.0, 100.0, 10.0), (0.5, 5.0, 10.0), (2.0, 25.0, 20.0)):
        y = np.linspace(-a_s, a_s, 2_000_001)
        bottom = superellipse_z(y, a_s, b_s, n_s) + b_s <= 0.5
        sampled = bottom.sum() * (y[1] - y[0])
        assert flat_length(n_s, a_s, b_s) == pytest.approx(sampled, rel=1e-4, abs=1e-5)
    assert flat_length(np.inf, 1.0, 1.0) == 2.0
    assert flat_length(1.0, 25.0, 10.0) == pytest.approx(2 * 25.0 * 0.5 / 10.0)
    # the paper's optimum: a bottom 149 D long, ten times the default's 15 D box
    _, contrasts = _answer(_runs({(5.0, 100.0, 10.0): 0.55, (np.inf, 1.0, 1.0): 0.41}), ["5a"])
    assert contrasts.loc[0, "first_flat_over_box"] == pytest.approx(148.6 / 15.0, rel=1e-3)


def test_every_claim_names_its_figure_and_kind():
    for claim in CLAIMS.values():
        assert claim.kind in ("higher", "same", "value") and claim.figure
        assert bool(claim.pairs) != bool(claim.spreader)


def test_runs_pair_only_on_the_same_pour_of_a_seed():
    """The straight edge spread on one machine's pours of beds 101-103, the
    optimum on another's (same seeds, other digests): nothing pairs, the
    difference is Welch's; on the same pours all three pair."""
    runs = _runs({(5.0, 100.0, 10.0): 0.55, (np.inf, 1.0, 1.0): 0.41}, noise=0.002)
    edge = np.isinf(runs["n_s"])
    same = runs.assign(bed_digest=runs["seed"].map(lambda s: f"a{s}ffff"))
    _, contrasts = _answer(same, ["5a"])
    assert contrasts.loc[0, "pairs"] == 3
    assert contrasts.loc[0, "beds"] == "101/a101ff, 102/a102ff, 103/a103ff"
    other = same.assign(bed_digest=np.where(edge, same["bed_digest"], "b0000000"))
    _, contrasts = _answer(other, ["5a"])
    assert contrasts.loc[0, "pairs"] == 0 and contrasts.loc[0, "beds"] == ""
