"""The code fingerprints of the rules' scripts: the cache that spares each
Snakemake start the parse gives the digests the parse gives, is keyed by
content (an edited file is parsed again), and is never needed."""

import json
from pathlib import Path

import pytest

from powderbed import fingerprint as fp
from tests.conftest import ROOT

SCRIPTS = sorted((ROOT / "workflow/scripts").glob("*.py"))


def _new_process(monkeypatch, cache: Path) -> None:
    """The module as a fresh process finds it, its cache at `cache`."""
    monkeypatch.setattr(fp, "CACHE", cache)
    for cached in (fp._content, fp._stored, fp._imported, fp._tree, fp._syntax):
        cached.cache_clear()
    fp._added.clear()


@pytest.fixture(autouse=True)
def leaves_no_cache_behind():
    """Nothing a test added is written at exit to the user's cache."""
    yield
    for cached in (fp._content, fp._stored, fp._imported):
        cached.cache_clear()
    fp._added.clear()


@pytest.fixture
def parsed(monkeypatch, tmp_path):
    """Every script's fingerprint as the parse gives it, with no cache."""
    _new_process(monkeypatch, tmp_path / "none" / "cache.json")
    monkeypatch.setattr(fp, "save_cache", lambda: None)
    digests = {s.name: fp.fingerprint(s) for s in SCRIPTS}
    monkeypatch.undo()
    return digests


def test_a_fingerprint_read_from_the_cache_is_the_one_the_parse_gives(
    parsed, monkeypatch, tmp_path
):
    cache = tmp_path / "cache" / "fingerprints.json"
    _new_process(monkeypatch, cache)
    assert {s.name: fp.fingerprint(s) for s in SCRIPTS} == parsed
    fp.save_cache()
    assert cache.stat().st_size > 0
    _new_process(monkeypatch, cache)

    def not_parsed(*args):
        raise AssertionError("parsed although cached")

    monkeypatch.setattr(fp, "_syntax", not_parsed)
    monkeypatch.setattr(fp, "_parsed_imports", not_parsed)
    assert {s.name: fp.fingerprint(s) for s in SCRIPTS} == parsed


def test_an_edited_file_is_parsed_again(monkeypatch, tmp_path):
    cache = tmp_path / "fingerprints.json"
    script = tmp_path / "script.py"
    script.write_text("from powderbed.dem import base\n")
    _new_process(monkeypatch, cache)
    assert fp._imported(script) == {"powderbed", "powderbed.dem", "powderbed.dem.base"}
    fp.save_cache()
    script.write_text("import powderbed.analysis.sweep\n")
    _new_process(monkeypatch, cache)
    assert fp._imported(script) == {"powderbed", "powderbed.analysis", "powderbed.analysis.sweep"}


@pytest.mark.parametrize("kind", ["corrupt", "wrong values", "unwritable"])
def test_a_corrupt_or_unwritable_cache_costs_a_parse_not_a_wrong_digest(
    parsed, monkeypatch, tmp_path, kind
):
    cache = tmp_path / "fingerprints.json"
    if kind == "corrupt":
        cache.write_text('{"imports": [')
    elif kind == "wrong values":
        # every entry a warm cache holds, its value not one the module writes
        _new_process(monkeypatch, cache)
        for script in SCRIPTS:
            fp.fingerprint(script)
        fp.save_cache()
        cache.write_text(json.dumps({key: 7 for key in json.loads(cache.read_text())}))
    else:
        (tmp_path / "a_file").write_text("")
        cache = tmp_path / "a_file" / "fingerprints.json"  # below a file: no folder can be made
    _new_process(monkeypatch, cache)
    assert {s.name: fp.fingerprint(s) for s in SCRIPTS} == parsed
    fp.save_cache()
    _new_process(monkeypatch, cache)
    assert {s.name: fp.fingerprint(s) for s in SCRIPTS} == parsed
