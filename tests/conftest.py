import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
D = 1.0e-4  # sphere diameter of the paper, m
RHO = 1300.0


@pytest.fixture
def lmp():
    """A fresh in-process LAMMPS instance, closed after the test."""
    from lammps import lammps

    instance = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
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
