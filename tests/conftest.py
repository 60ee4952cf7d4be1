import compileall
import os
from pathlib import Path

import pytest

from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]
D = 1.0e-4  # sphere diameter of the paper, m
RHO = 1300.0

# the test scene: its overlay on the default config, merged as Snakemake merges them
TEST_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / ".test/config/config.yaml")
# a small rod bed, thick enough that the box below its surface holds whole rods
ROD_SCENE = {
    "domain": {"width": 6.0, "bed_length": 14.0, "floor": "smooth"},
    "bed": {**TEST_CONFIG["bed"], "thickness": 6.0},
    "spreading": {**TEST_CONFIG["spreading"], "gap": 4.0},
}


@pytest.fixture
def lmp():
    """A fresh in-process LAMMPS instance, closed after the test."""
    from powderbed.dem.engine import lammps_instance

    instance = lammps_instance()
    yield instance
    instance.close()


@pytest.fixture(scope="session")
def paper_contact():
    from powderbed.dem.contact import ContactModel

    return ContactModel(
        k_n=1500.0,
        restitution=0.5,
        kt_over_kn=2 / 7,
        gammat_over_gamman=0.5,
        friction=0.5,
        rolling_friction=0.005,
    )


os.environ.setdefault("OMP_NUM_THREADS", "1")


@pytest.fixture(scope="session")
def rods(tmp_path_factory):
    """The test config's rod templates as molecule files."""
    from powderbed.grains.rods import write_rod_molecules

    m, r = TEST_CONFIG["material"], TEST_CONFIG["rods"]
    return write_rod_molecules(
        tmp_path_factory.mktemp("rods"),
        r["aspect_ratios"],
        m["sphere_diameter"],
        r["overlap"],
        m["density"],
    )


def pour_rod_bed(folder: Path, rods: list[Path], seed: int, floor: str = "smooth") -> Path:
    """A settled bed of ROD_SCENE (on `floor`) in `folder`/bed{seed} (real LAMMPS, ~8 s)."""
    from powderbed.dem.rainfall import pour_bed

    out = folder / f"bed{seed}"
    sections = {
        "material": TEST_CONFIG["material"],
        "contact": TEST_CONFIG["contact"],
        "domain": {**ROD_SCENE["domain"], "floor": floor},
        "bed": {**ROD_SCENE["bed"], "seed": seed},
    }
    pour_bed(sections, rods, TEST_CONFIG["rods"]["fractions"], out)
    return out


@pytest.fixture(scope="session")
def rod_bed(tmp_path_factory, rods):
    """One settled bed of ROD_SCENE (seed 11), shared by the tests that spread it."""
    return pour_rod_bed(tmp_path_factory.mktemp("rod_bed"), rods, 11)


# ROD_SCENE's domain on the rough base (the default's floor)
ROUGH = {**ROD_SCENE["domain"], "floor": "rough"}


@pytest.fixture(scope="session")
def rough_bed(tmp_path_factory, rods):
    """The same pour (seed 11) on the rough base, shared by the tests that spread it."""
    return pour_rod_bed(tmp_path_factory.mktemp("rough_bed"), rods, 11, floor="rough")


def base_centres(dump: Path, base_type: int):
    """The rough base's sphere centres in a dump, in the order of (y, x)."""
    from powderbed.dem.dump import read_dump

    spheres = read_dump(dump).spheres
    base = spheres[spheres["type"] == base_type].sort_values(["y", "x"])
    return base[["x", "y", "z"]].to_numpy()


def rod_blade_run(bed: Path, out: Path, row: dict | None = None, **sections) -> dict:
    """`powderbed.spreaders.blade.blade_run`'s arguments for a blade run of ROD_SCENE
    on `bed`, written to `out` (JSON-ready: a child process takes them too):
    the test config's last sweep row unless `row`, its sections unless given
    in `sections` (material, contact, domain, spreading, blade, run)."""
    row = row or TEST_CONFIG["sweep"][-1]
    scene = {
        "material": TEST_CONFIG["material"],
        "contact": TEST_CONFIG["contact"],
        "domain": ROD_SCENE["domain"],
        "spreading": ROD_SCENE["spreading"],
        "blade": TEST_CONFIG["blade"],
        "run": TEST_CONFIG["run"],
        **sections,
    }
    return {
        "sections": scene,
        "row": {k: row[k] for k in ("n_s", "a_s", "b_s", "velocity")},
        "bed": str(bed),
        "out": str(out),
    }


def signed_checkpoint(folder: Path, pid: int | None = None, host: str | None = None) -> None:
    """The project's OWNER file in `folder`, as a run leaves it: by default a
    run that has ended (a child process that has exited), on this host."""
    import json
    import socket
    import subprocess
    import sys
    import time

    from powderbed.dem import checkpoint

    if pid is None:
        done = subprocess.run(
            [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
        )
        pid = int(done.stdout)
    folder.mkdir(parents=True, exist_ok=True)
    owner = {
        "tag": checkpoint.OWNER_TAG,
        "host": host or socket.gethostname(),
        "pid": pid,
        "pid_start": checkpoint._process_start(pid),
        "started": time.time(),
    }
    (folder / checkpoint.OWNER).write_text(json.dumps(owner))


def committed_checkpoint(folder: Path, step: int, key: str, size: int = 1000) -> None:
    """A finished checkpoint of `step` as an ended run leaves it: a restart
    file with LAMMPS's header, committed (`_commit`: checked, marker written)."""
    from powderbed.dem import checkpoint

    signed_checkpoint(folder)
    (folder / f"step{step}.restart").write_bytes(
        checkpoint.RESTART_MAGIC + b"x" * (size - len(checkpoint.RESTART_MAGIC))
    )
    checkpoint._commit(folder, step, key, previous=None)


# the longest test files, longest first (`pytest --durations=0`, summed per
# file: docs/performance.md, "The test suite"): `make test` hands a file to
# each worker in collection order (--dist loadfile), so these start first and
# the short files fill in around them instead of one long file ending last
LONGEST_FIRST = (
    "test_workflow.py",
    "test_workflow_plans.py",
    "test_checkpoint.py",
    "test_window.py",
)


def pytest_configure(config):
    # an environment that sets PYTHONDONTWRITEBYTECODE (this machine's does)
    # has every Python the suite starts, each Snakemake start and each job,
    # compile the package from source; compiled here once, they read it
    if not hasattr(config, "workerinput"):  # the controller, not each worker
        compileall.compile_dir(ROOT / "src", quiet=1)


def pytest_collection_modifyitems(items):
    def rank(item):
        name = item.path.name
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)  # stable: each file's tests keep their order
