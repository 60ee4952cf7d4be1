"""The scene study's record (powderbed.record): each analysed run a row,
a run measured again replacing its row, an analysis that does not name its
scene refused before it could be recorded under none."""

import json

import pytest

from powderbed.record import KEY, collect, merged


def _metrics(root, scene="rough", seed=101, phi_s=0.58, **extra):
    folder = root / f"L24.0/{scene}/seed{seed}/blade/n_s~5.0/a_s~10.0/b_s~10.0/velocity~0.1"
    folder.mkdir(parents=True, exist_ok=True)
    run = {
        "bed_length": 24.0,
        "scene": scene,
        "bed_scene": scene,
        "seed": seed,
        "bed_digest": f"digest{seed}",
        "spreader": "blade",
        "n_s": 5.0,
        "a_s": 10.0,
        "b_s": 10.0,
        "velocity": 0.1,
        "phi_s": phi_s,
        "warnings": "",
        **extra,
    }
    (folder / "metrics.json").write_text(json.dumps(run))
    return folder / "metrics.json"


def test_each_analysed_run_is_a_row_of_its_scene_and_bed(tmp_path):
    for seed in (101, 102):
        _metrics(tmp_path, seed=seed)
    _metrics(tmp_path, scene="smooth")
    runs = collect(tmp_path)
    assert len(runs) == 3
    assert sorted(runs["scene"]) == ["rough", "rough", "smooth"]
    assert runs["warnings"].isna().all()
    assert runs["commit"].str.fullmatch(r"[0-9a-f]{4,}").all()


def test_a_run_measured_again_replaces_its_row_and_an_unchanged_one_keeps_its_date(tmp_path):
    _metrics(tmp_path, seed=101, phi_s=0.58)
    _metrics(tmp_path, seed=102, phi_s=0.57)
    record = tmp_path / "runs.csv"
    merged(record, collect(tmp_path)).assign(recorded="2026-01-01").to_csv(record, index=False)
    _metrics(tmp_path, seed=101, phi_s=0.60)
    runs = merged(record, collect(tmp_path)).set_index("seed")
    assert len(runs) == 2
    assert runs.loc[101, "phi_s"] == 0.60 and runs.loc[101, "recorded"] != "2026-01-01"
    assert runs.loc[102, "recorded"] == "2026-01-01"
    assert not runs.reset_index().duplicated(subset=KEY).any()


def test_an_analysis_naming_no_scene_is_refused_naming_its_file(tmp_path):
    _metrics(tmp_path, seed=101)
    old = _metrics(tmp_path, seed=102)
    run = json.loads(old.read_text())
    run["floor"] = run.pop("scene")
    old.write_text(json.dumps(run))
    with pytest.raises(SystemExit, match=r"seed102/.*metrics.json \(and 0 more\) names no `scene`"):
        collect(tmp_path)
    assert collect(tmp_path / "no_runs").empty
