"""Spreading runs of the config's sections, for the rules and the tests:
the scene, and `spread` of a spreader on a bed folder (each kind's module
makes its spreader from the config: `blade_of`, `roller_of`)."""

from pathlib import Path

from powderbed.dem.engine import LOCAL_LAUNCHER
from powderbed.dem.scene import Scene
from powderbed.dem.spreading import BedInput, Pass, Spreader, run_inputs, spread
from powderbed.dem.summaries import RunSummary

# the sweep row of one blade run
SWEEP_COLUMNS = ["n_s", "a_s", "b_s", "velocity"]


# the sections of the config a spreading run uses (`run`: thermo_interval,
# checkpoint_steps; `active_window`, when given)
SPREADING_SECTIONS = ("material", "contact", "domain", "spreading", "run", "active_window")


def spreading_scene(
    sections: dict, ranks: int = 1, launcher: str = LOCAL_LAUNCHER, code: str = ""
) -> Scene:
    run = sections["run"]
    return Scene.from_config(
        sections["material"],
        sections["contact"],
        sections["domain"],
        ranks=ranks,
        launcher=launcher,
        code=code,
        thermo_interval=run["thermo_interval"],
        checkpoint_steps=run["checkpoint_steps"],
        # the tradeoff's and finite-size study's runs are given none
        snapshots=run.get("snapshots", 0),
        window=sections.get("active_window"),
    )


def spread_run(
    sections: dict,
    spreader: Spreader,
    bed: Path | str,
    out: Path | str,
    ranks: int = 1,
    launcher: str = LOCAL_LAUNCHER,
    bare: bool = False,
    code: str = "",
) -> RunSummary:
    """One spreading run of the config's `sections` (SPREADING_SECTIONS) on
    the bed in folder `bed`, its files in folder `out` (`code`: Scene.code)."""
    scene = spreading_scene(sections, ranks, launcher, code)
    d = scene.diameter
    Path(out).mkdir(parents=True, exist_ok=True)
    return spread(
        scene,
        spreader,
        BedInput.in_folder(bed),
        Pass.from_config(sections["spreading"], sections["domain"], d),
        Path(out),
        inputs=run_inputs({k: sections[k] for k in ("contact", "material", "domain", "spreading")}),
        bare=bare,
    )
