"""A spreading run on 2 MPI ranks gives the bed of a 1-rank run, within the
spread between two replicate beds (real LAMMPS, MPICH's mpiexec)."""

import numpy as np
import pytest
import yaml

from powderbed.analysis.bed import analyse_bed
from powderbed.analysis.dump import read_dump
from powderbed.dem.runs import rainfall_bed, spread_with_blade
from powderbed.grains.molecule import write_molecule
from powderbed.grains.rods import rod_template
from tests.conftest import ROOT

CONFIG = yaml.safe_load((ROOT / ".test/config/config.yaml").read_text())
# a layer thick enough that the box below its surface holds whole rods
SCENE = {
    "domain": {"width": 6.0, "bed_length": 14.0},
    "bed": {**CONFIG["bed"], "thickness": 6.0},
    "spreading": {**CONFIG["spreading"], "gap": 4.0},
}
BOX_Y = (2.0, 12.0)


@pytest.fixture(scope="module")
def rods(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rods")
    m, r = CONFIG["material"], CONFIG["rods"]
    paths = []
    for ar in r["aspect_ratios"]:
        path = folder / f"rod_Ar{ar}.mol"
        write_molecule(path, rod_template(ar, m["sphere_diameter"], r["overlap"], m["density"]))
        paths.append(path)
    return paths


def _bed(tmp, rods, seed):
    out = tmp / f"bed{seed}"
    out.mkdir()
    bed = {**SCENE["bed"], "seed": seed}
    rainfall_bed(
        rods,
        CONFIG["rods"]["fractions"],
        CONFIG["material"],
        CONFIG["contact"],
        SCENE["domain"],
        bed,
        1,
        out / "bed.restart",
        out / "bed.dump",
        out / "bed.json",
        out / "log.lammps",
    )
    return out


def _spread_phi(bed_dir, out, ranks):
    out.mkdir()
    row = CONFIG["sweep"][-1]
    run = {**CONFIG["run"], "ranks_spreading": ranks}
    info = spread_with_blade(
        bed_dir / "bed.restart",
        bed_dir / "bed.dump",
        bed_dir / "bed.json",
        CONFIG["material"],
        CONFIG["contact"],
        SCENE["domain"],
        SCENE["spreading"],
        CONFIG["blade"],
        run,
        row["n_s"],
        row["a_s"],
        row["b_s"],
        row["velocity"],
        out / "final.dump",
        out / "log.lammps",
        out / "run.json",
    )
    assert info["ranks"] == ranks
    d = CONFIG["material"]["sphere_diameter"]
    bed = read_dump(out / "final.dump")
    metrics = analyse_bed(
        bed,
        footprint=np.array([bed.box[0], np.array(BOX_Y) * d]),
        depth=0.0,
        n_samples=1000,
        type_volumes={int(t): v for t, v in info["type_volumes"].items()},
        mean_volume=info["mean_body_volume"],
    )
    assert metrics["n_bodies"] >= 5, metrics
    return metrics["phi_s"]


def test_two_ranks_give_the_phi_s_of_one_within_the_replicate_spread(tmp_path, rods):
    """Summing forces in another order makes a chaotic run another
    realisation: the 2-rank bed must differ from the 1-rank one no more than
    replicate beds (three seeds) differ among themselves."""
    beds = [_bed(tmp_path, rods, seed) for seed in (11, 12, 13)]
    one = [_spread_phi(bed, tmp_path / f"one{k}", 1) for k, bed in enumerate(beds)]
    two = _spread_phi(beds[0], tmp_path / "two", 2)
    spread = max(one) - min(one)
    print(f"phi_s: 1 rank {one}, 2 ranks {two:.4f} on the first bed")
    assert abs(two - one[0]) <= spread, (one, two)
