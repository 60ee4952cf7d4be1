"""A spreading run on 2 MPI ranks gives the bed of a 1-rank run, within the
spread between two replicate beds (real LAMMPS, MPICH's mpiexec)."""

import numpy as np
import pytest

from powderbed.analysis.bed import analyse_bed
from powderbed.dem.dump import read_dump
from powderbed.spreaders.blade import blade_run
from tests.conftest import TEST_CONFIG, pour_rod_bed, rod_blade_run

pytestmark = pytest.mark.slow  # real LAMMPS

BOX_Y = (2.0, 12.0)


def _spread_phi(bed_dir, out, ranks):
    out.mkdir()
    info = blade_run(**rod_blade_run(bed_dir, out), ranks=ranks)
    assert info.ranks == ranks
    d = TEST_CONFIG["material"]["sphere_diameter"]
    bed = read_dump(out / "final.dump")
    metrics = analyse_bed(
        bed,
        footprint=np.array([bed.box[0], np.array(BOX_Y) * d]),
        depth=0.0,
        n_samples=1000,
        type_volumes=info.type_volumes,
        mean_volume=info.mean_body_volume,
    )
    assert metrics["n_bodies"] >= 5, metrics
    return metrics["phi_s"]


def test_two_ranks_give_the_phi_s_of_one_within_the_replicate_spread(tmp_path, rods, rod_bed):
    """Summing forces in another order makes a chaotic run another
    realisation: the 2-rank bed must differ from the 1-rank one no more than
    replicate beds (three seeds) differ among themselves."""
    beds = [rod_bed] + [pour_rod_bed(tmp_path, rods, seed) for seed in (12, 13)]
    one = [_spread_phi(bed, tmp_path / f"one{k}", 1) for k, bed in enumerate(beds)]
    two = _spread_phi(beds[0], tmp_path / "two", 2)
    spread = max(one) - min(one)
    print(f"phi_s: 1 rank {one}, 2 ranks {two:.4f} on the first bed")
    assert abs(two - one[0]) <= spread, (one, two)
