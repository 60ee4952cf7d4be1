"""Reading LAMMPS text dumps of sphere beds."""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class Bed:
    """Spheres of a bed: a table with x, y, z, radius and body (one id per rigid
    body; a sphere without a body is its own), the box and its periodicity."""

    spheres: pd.DataFrame
    box: np.ndarray  # 3 x 2, lo/hi per axis
    periodic: tuple[bool, bool, bool]


def read_dump(path: Path | str) -> Bed:
    """Read the last snapshot of a LAMMPS text dump with columns
    `id [mol] x y z radius` (in any order, others ignored)."""
    path = Path(path)
    lines = path.read_text().splitlines()
    starts = [i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise ValueError(f"{path}: not a LAMMPS text dump (no 'ITEM: TIMESTEP')")
    snap = lines[starts[-1] :]
    try:
        n = int(snap[3])
        bounds_header = snap[4].split()
        box = np.array([[float(v) for v in snap[5 + k].split()[:2]] for k in range(3)])
        columns = snap[8].split()[2:]
    except (IndexError, ValueError) as err:
        raise ValueError(f"{path}: malformed dump header ({err})") from err
    if "xy" in bounds_header:
        raise ValueError(f"{path}: triclinic boxes are not supported for bed analysis")
    flags = bounds_header[-3:]
    periodic = tuple(f == "pp" for f in flags)
    missing = [c for c in ("id", "x", "y", "z", "radius") if c not in columns]
    if missing:
        raise ValueError(f"{path}: dump lacks the column(s) {', '.join(missing)}")
    rows = snap[9 : 9 + n]
    if len(rows) != n:
        raise ValueError(f"{path}: dump promises {n} atoms but holds {len(rows)}")
    data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(columns))
    table = pd.DataFrame(data, columns=columns)
    if not np.isfinite(table[["x", "y", "z", "radius"]].to_numpy()).all():
        raise ValueError(f"{path}: non-numeric or infinite coordinates or radii")
    ids = table["id"].astype(np.int64)
    if "mol" in table and (table["mol"] > 0).any():
        mol = table["mol"].astype(np.int64)
        # spheres of molecule 0 belong to no body: each is its own
        body = np.where(mol > 0, mol, -ids)
    else:
        body = -ids
    spheres = pd.DataFrame(
        {
            "body": body,
            "x": table["x"],
            "y": table["y"],
            "z": table["z"],
            "radius": table["radius"],
            "type": table["type"].astype(np.int64) if "type" in table else 1,
        }
    )
    return Bed(spheres=spheres, box=box, periodic=periodic)
