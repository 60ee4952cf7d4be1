"""Time series of Eq. 7's stress from a shear-flow run: the steady state and
its averages.

The start of the steady state is found with the marginal standard error
rule, MSER-5 (White 1997): the series is cut into batches of 5 samples and
the first d batches are dropped where d minimises the squared standard error
of the rest, var(rest) / len(rest); d is searched over the first half only,
so at least half the run is always averaged. The standard error of the
average comes from 10 batch means of the steady part, which keeps it honest
when neighbouring samples are correlated.
"""

from pathlib import Path

import numpy as np
import pandas as pd

MSER_BATCH = 5
ERROR_BATCHES = 10

_COMPONENTS = ("xx", "yy", "zz", "xy", "xz", "yz")


def read_stress_series(path: Path | str) -> pd.DataFrame:
    """The file `fix ave/time` wrote (columns step, strain, then Eq. 7's
    collisional and kinetic parts and LAMMPS's pressure, 6 components each);
    adds P and sigma_xy of Eq. 7 and LAMMPS's P."""
    names = [
        "step",
        "strain",
        *(f"{part}_{c}" for part in ("coll", "kin", "lammps") for c in _COMPONENTS),
    ]
    df = pd.read_csv(path, sep=r"\s+", comment="#", header=None, names=names)
    total = {c: df[f"coll_{c}"] + df[f"kin_{c}"] for c in _COMPONENTS}
    df["pressure"] = (total["xx"] + total["yy"] + total["zz"]) / 3.0
    df["sigma_xy"] = total["xy"]
    df["pressure_lammps"] = (df["lammps_xx"] + df["lammps_yy"] + df["lammps_zz"]) / 3.0
    return df


def steady_state_start(values: np.ndarray) -> int:
    """Index of the first steady sample by MSER-5 (module docstring)."""
    n_batches = len(values) // MSER_BATCH
    if n_batches < 2:
        return 0
    batches = values[: n_batches * MSER_BATCH].reshape(n_batches, MSER_BATCH).mean(axis=1)
    scores = [np.var(batches[d:]) / (n_batches - d) for d in range(n_batches // 2 + 1)]
    return int(np.argmin(scores)) * MSER_BATCH


def mean_and_error(values: np.ndarray) -> tuple[float, float]:
    """Mean and its standard error from ERROR_BATCHES batch means."""
    n = len(values) // ERROR_BATCHES * ERROR_BATCHES
    if n < ERROR_BATCHES:
        return float(np.mean(values)), float("nan")
    means = values[len(values) - n :].reshape(ERROR_BATCHES, -1).mean(axis=1)
    return float(np.mean(values)), float(np.std(means, ddof=1) / np.sqrt(ERROR_BATCHES))


def steady_stress(series: pd.DataFrame) -> dict:
    """Averages over the steady state, detected on the pressure: P, sigma_xy,
    their collisional and kinetic parts and LAMMPS's P, with standard errors
    and the averaging window (in shear strain)."""
    start = steady_state_start(series["pressure"].to_numpy())
    steady = series.iloc[start:]
    out = {
        "steady_from_strain": float(steady["strain"].iloc[0]),
        "steady_to_strain": float(steady["strain"].iloc[-1]),
        "n_samples": len(steady),
    }
    columns = {
        "pressure": steady["pressure"],
        "sigma_xy": steady["sigma_xy"],
        "pressure_collisional": (steady["coll_xx"] + steady["coll_yy"] + steady["coll_zz"]) / 3,
        "pressure_kinetic": (steady["kin_xx"] + steady["kin_yy"] + steady["kin_zz"]) / 3,
        "pressure_lammps": steady["pressure_lammps"],
    }
    for name, values in columns.items():
        out[name], out[f"{name}_error"] = mean_and_error(values.to_numpy())
    return out
