"""Reading LAMMPS text dumps of sphere beds: the columns and formats people
have (radius or diameter; wrapped, unwrapped or scaled coordinates; gzipped;
one snapshot of several)."""

import gzip
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

# coordinate columns LAMMPS writes, by kind: wrapped, unwrapped, scaled (box
# fractions), scaled and unwrapped
COORDINATES = {
    "x": ("x", "y", "z"),
    "xu": ("xu", "yu", "zu"),
    "xs": ("xs", "ys", "zs"),
    "xsu": ("xsu", "ysu", "zsu"),
}


@dataclass(frozen=True)
class Bed:
    """Spheres of a bed: a table with x, y, z, radius and body (one id per rigid
    body; a sphere without a body is its own), the box and its periodicity."""

    spheres: pd.DataFrame
    box: np.ndarray  # 3 x 2, lo/hi per axis
    periodic: tuple[bool, bool, bool]
    step: int  # the snapshot's timestep


def _lines(path: Path) -> list[str]:
    """The dump's lines, gunzipped if it is compressed (by content, not name)."""
    raw = path.read_bytes()
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as err:
            raise ValueError(f"{path}: a damaged or truncated gzip file ({err})") from err
    try:
        return raw.decode("utf-8").splitlines()
    except UnicodeDecodeError as err:
        raise ValueError(
            f"{path}: not a LAMMPS text dump (binary content; a binary or compressed dump "
            "other than gzip cannot be read: write it with `dump custom` as text)"
        ) from err


def read_dump(path: Path | str, step: int | None = None) -> Bed:
    """Read one snapshot (the last, or that of timestep `step`) of a LAMMPS
    text dump with columns `id [mol] [type]`, a position (`x y z`, `xu yu zu`,
    `xs ys zs` or `xsu ysu zsu`) and `radius` or `diameter`, in any order
    (others ignored); gzipped or not."""
    path = Path(path)
    lines = _lines(path)
    starts = [i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise ValueError(f"{path}: not a LAMMPS text dump (no 'ITEM: TIMESTEP')")
    steps = [_int(lines, i + 1, path) for i in starts]
    if step is None:
        at = starts[-1]
    elif step in steps:
        at = starts[steps.index(step)]
    else:
        raise ValueError(f"{path}: no snapshot of timestep {step} (it holds {steps})")
    snap = lines[at:]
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
    kind = next((k for k, names in COORDINATES.items() if set(names) <= set(columns)), None)
    size = "radius" if "radius" in columns else "diameter" if "diameter" in columns else None
    missing = [c for c in ("id",) if c not in columns]
    if kind is None:
        missing.append("x y z (or xu yu zu, xs ys zs, xsu ysu zsu)")
    if size is None:
        missing.append("radius (or diameter)")
    if missing:
        raise ValueError(f"{path}: dump lacks the column(s) {', '.join(missing)}")
    rows = snap[9 : 9 + n]
    if len(rows) != n or any(r.startswith("ITEM:") for r in rows):
        raise ValueError(f"{path}: dump promises {n} atoms but its snapshot holds fewer")
    # by hand, not pandas.read_csv: read_csv takes a row with a field too many
    # (the first field becomes the index, or with index_col=False the last
    # is dropped) and fills a short row with NaN, so a strict read needs this
    # split per row anyway; the values are the same (docs/performance.md)
    try:
        data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(columns))
    except ValueError as err:
        raise ValueError(f"{path}: a row that is not {len(columns)} numbers ({err})") from err
    table = pd.DataFrame(data, columns=columns)
    xyz = table[list(COORDINATES[kind])].to_numpy().copy()
    if kind in ("xs", "xsu"):
        xyz = box[:, 0] + xyz * (box[:, 1] - box[:, 0])
    for k in np.flatnonzero(periodic):
        # unwrapped coordinates back into the periodic box (the rest as written)
        lo, hi = box[k]
        outside = (xyz[:, k] < lo) | (xyz[:, k] >= hi)
        xyz[outside, k] = lo + np.mod(xyz[outside, k] - lo, hi - lo)
    radius = table[size].to_numpy() / (2.0 if size == "diameter" else 1.0)
    if not (np.isfinite(xyz).all() and np.isfinite(radius).all()):
        raise ValueError(f"{path}: non-numeric or infinite coordinates or radii")
    if (radius <= 0).any():
        bad = table["id"][radius <= 0].astype(np.int64).tolist()
        raise ValueError(f"{path}: atoms {bad[:5]} ({len(bad)} in all) have a radius <= 0")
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
            "x": xyz[:, 0],
            "y": xyz[:, 1],
            "z": xyz[:, 2],
            "radius": radius,
            "type": table["type"].astype(np.int64) if "type" in table else 1,
        }
    )
    return Bed(spheres=spheres, box=box, periodic=periodic, step=steps[starts.index(at)])


def _int(lines: list[str], k: int, path: Path) -> int:
    try:
        return int(lines[k])
    except (IndexError, ValueError) as err:
        raise ValueError(f"{path}: malformed dump header ({err})") from err


def read_snapshot(path: Path | str) -> tuple[pd.DataFrame, np.ndarray]:
    """A one-snapshot LAMMPS text dump (a `write_dump`'s): its columns as
    written, and its box (3 x 2, lo/hi per axis). Fast, and checks nothing:
    for what people hand in, `read_dump`."""
    with open(path) as f:
        header = [next(f) for _ in range(9)]
    box = np.array([[float(v) for v in header[5 + k].split()[:2]] for k in range(3)])
    columns = header[8].split()[2:]
    if int(header[3]) == 0:
        return pd.DataFrame(columns=columns, dtype=float), box
    table = pd.read_csv(path, skiprows=9, sep=" ", header=None, names=columns, usecols=columns)
    return table, box
