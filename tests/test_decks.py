"""Golden decks: the LAMMPS input a fixed small scene generates (a blade run,
a roller run, a shear run; every checkpoint segment), compared with the files
under tests/data/decks, so that a change to a deck is seen in review. After a
deliberate change, rewrite them with `POWDERBED_WRITE_DECKS=1 pytest
tests/test_decks.py` and say in the commit why the deck changed."""

import math
import os
import re
from pathlib import Path

import pytest

from powderbed.config import shear_templates
from powderbed.dem.checkpoint import CHECKPOINT_DIR, segment_ends, segment_text, segments
from powderbed.dem.scene import Scene
from powderbed.dem.shear import ShearSettings
from powderbed.dem.shear.deck import shear_deck
from powderbed.dem.shear.lattice import write_assembly_data
from powderbed.dem.shear.run import shear_guard, shear_plan, shear_stress_part
from powderbed.dem.spreading import BedInput, Pass, plan_spread
from powderbed.spreaders.blade import SuperEllipseBlade
from powderbed.spreaders.roller import Roller
from tests.conftest import ROOT, TEST_CONFIG

DATA = ROOT / "tests/data/decks"
BED = DATA / "bed"
DOMAIN = {"width": 6.0, "bed_length": 14.0, "floor": "smooth"}
SPREADING = {**TEST_CONFIG["spreading"], "gap": 4.0}
# the timestep the golden decks were written with (the test config's is 0.1)
CONTACT = {**TEST_CONFIG["contact"], "timestep_fraction": 0.05}


def _scene(checkpoint_steps: int) -> Scene:
    return Scene.from_config(
        TEST_CONFIG["material"],
        CONTACT,
        DOMAIN,
        thermo_interval=TEST_CONFIG["run"]["thermo_interval"],
        checkpoint_steps=checkpoint_steps,
    )


def _normalised(text: str, run: Path) -> str:
    return text.replace(str(run.resolve()), "<RUN>").replace(str(BED.resolve()), "<BED>")


def _spreading_decks(tmp: Path, kind: str) -> dict[str, str]:
    scene = _scene(checkpoint_steps=60000)
    d = scene.diameter
    if kind == "blade":
        row = {"n_s": 5.0, "a_s": 4.0, "b_s": 4.0, "velocity": 0.25}
        spreader = SuperEllipseBlade.from_config(
            row, TEST_CONFIG["blade"], SPREADING["gap"], DOMAIN, d
        )
    else:
        spreader = Roller.from_config(0.25, TEST_CONFIG["roller"], SPREADING["gap"], d)
    run = tmp / kind
    run.mkdir()
    plan = plan_spread(
        scene,
        spreader,
        BedInput.in_folder(BED),
        Pass.from_config(SPREADING, DOMAIN, d),
        run,
        bare=False,
    )
    folder = run / CHECKPOINT_DIR
    decks = {}
    for segment in segments(plan.first, plan.segment_ends(scene.checkpoint_steps), folder):
        name = "in.spread" + (f".from{segment.start}" if segment.restart else "")
        text = segment_text(segment, plan.deck(segment), folder)
        decks[f"{kind}.{name}"] = _normalised(text, run)
    if kind == "blade":
        decks["blade.data"] = (run / "blade.data").read_text()
    return decks


def _shear_decks(tmp: Path) -> dict[str, str]:
    scene = _scene(checkpoint_steps=3000)
    templates, fractions = shear_templates(TEST_CONFIG)
    settings = ShearSettings.from_config(TEST_CONFIG["shear"])
    plan, assembly = shear_plan(scene, templates, fractions, settings, 0.4, 2000.0)
    run = tmp / "shear"
    run.mkdir()
    write_assembly_data(run / "assembly.data", assembly, templates)
    guard = shear_guard(scene, templates, assembly, 2000.0)
    folder = run / CHECKPOINT_DIR
    decks = {"assembly.data": (run / "assembly.data").read_text()}
    for segment in segments(0, segment_ends(0, plan.last, scene.checkpoint_steps), folder):
        name = "in.shear" + (f".from{segment.start}" if segment.restart else "")
        deck = shear_deck(scene, plan, segment, str(shear_stress_part(run, segment.start)), guard)
        decks[f"shear.{name}"] = _normalised(segment_text(segment, deck, folder), run)
    return decks


def test_generated_decks_are_the_golden_ones(tmp_path):
    decks = {
        **_spreading_decks(tmp_path, "blade"),
        **_spreading_decks(tmp_path, "roller"),
        **_shear_decks(tmp_path),
    }
    if os.environ.get("POWDERBED_WRITE_DECKS"):
        for old in DATA.glob("*.*"):
            old.unlink()
        for name, text in decks.items():
            (DATA / name).write_text(text)
    golden = {p.name: p.read_text() for p in DATA.glob("*.*")}
    assert sorted(decks) == sorted(golden)
    for name, text in decks.items():
        assert same_deck(text, golden[name]), f"{name} differs from tests/data/decks/{name}"


# machines differ in the last printed digit of a computed value (a blade
# sphere's mass: 1.697511895e-09 on one, ...894e-09 on another), never by this much
DECK_RTOL = 1e-9
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def same_deck(text: str, golden: str) -> bool:
    """The same commands and words, and numbers within DECK_RTOL of each other."""
    if NUMBER.split(text) != NUMBER.split(golden):
        return False
    ours, theirs = NUMBER.findall(text), NUMBER.findall(golden)
    return len(ours) == len(theirs) and all(
        math.isclose(float(a), float(b), rel_tol=DECK_RTOL, abs_tol=0.0)
        for a, b in zip(ours, theirs)
    )


def test_a_deck_differs_by_a_word_or_a_value_but_not_by_round_off():
    deck = "fix push blade move linear 0 0.25 0\nmass 1 1.697511895e-09\n"
    assert same_deck(deck, deck.replace("895e-09", "894e-09"))
    assert not same_deck(deck, deck.replace("895e-09", "1e-09"))
    assert not same_deck(deck, deck.replace("0.25", "0.2500001"))
    assert not same_deck(deck, deck.replace("linear", "wiggle"))
    assert not same_deck(deck, deck + "run 10\n")


@pytest.mark.parametrize("kind", ["blade", "roller"])
def test_a_later_segment_starts_from_its_checkpoint(tmp_path, kind):
    decks = _spreading_decks(tmp_path, kind)
    later = [text for name, text in decks.items() if ".from" in name]
    assert later and all("read_restart <RUN>/checkpoint/step" in text for text in later)
