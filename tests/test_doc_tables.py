"""The docs' tables that come from the record of runs are what the record
gives (powderbed.doc_tables), and the default objective is the one the
measure study chooses on it."""

import re

import pytest

from powderbed import doc_tables
from powderbed.measure_study import chosen_objective, measure_table, paper_match, scene_runs
from powderbed.prepare import load_config
from tests.conftest import ROOT


@pytest.mark.parametrize("doc", doc_tables.DOCS)
def test_every_generated_table_of_the_docs_is_what_the_record_gives(doc):
    stale = doc_tables.stale(ROOT / doc)
    assert not stale, f"{doc}: run `python -m powderbed.doc_tables` ({stale} differ)"


def test_a_number_edited_in_a_generated_table_is_caught(tmp_path):
    text = (ROOT / "docs/results.md").read_text()
    interval = re.compile(r"\[[+-]0\.(\d)")
    block = next(b for b in doc_tables.BLOCK.finditer(text) if interval.search(b[3]))
    body = block[3]
    # the first interval's first digit after the point, changed
    at = interval.search(body).start(1)
    edited = body[:at] + str((int(body[at]) + 1) % 10) + body[at + 1 :]
    doc = tmp_path / "results.md"
    doc.write_text(text.replace(body, edited))
    assert doc_tables.stale(doc) == [block[2]]


def test_the_default_objective_is_the_one_the_measure_study_chooses():
    record = doc_tables._record()
    runs = scene_runs(record, *doc_tables.STUDY_SCENES[0], doc_tables.VELOCITY)
    config = load_config(ROOT / "config/config.yaml")
    match = paper_match(measure_table(runs), config["paper_claims"]["same_bound"])
    objective, why = chosen_objective(match)
    assert config["analysis"]["objective"] == objective, why


def test_the_readme_is_short_and_its_tables_are_the_main_job_s():
    """The README's tables are the readme_tables rule's output on the main
    job's tables recorded in docs/main_job/ (the generated block, checked
    above); the README itself stays under 150 lines."""
    text = (ROOT / "README.md").read_text()
    assert "<!-- generated: readme_tables -->" in text
    assert len(text.splitlines()) <= 150
