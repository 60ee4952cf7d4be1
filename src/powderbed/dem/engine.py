"""Finding LAMMPS's libraries and running LAMMPS input decks.

The PyPI `lammps[mpi]` wheel links liblammps against MPICH's libmpi.so.12,
which the `mpich` wheel puts in the environment's lib/, off the loader path.
Preloading it (for the Python module) and setting the loader path of the
child process (for the `lmp` binary) means no user ever sets a variable.
"""

import ctypes
import os
import re
import subprocess
import sys
from pathlib import Path

from lammps.formats import LogFile

_MPI_SONAME = "libmpi.so.12"


class LammpsError(RuntimeError):
    """A LAMMPS run failed; the message is LAMMPS's own."""


def mpi_library_dir() -> Path:
    """The directory holding MPICH's libmpi.so.12 in this environment."""
    from importlib import metadata

    try:
        files = metadata.files("mpich") or []
    except metadata.PackageNotFoundError:
        files = []
    for f in files:
        if f.name == _MPI_SONAME:
            return Path(f.locate()).resolve().parent
    candidate = Path(sys.prefix) / "lib"
    if (candidate / _MPI_SONAME).exists():
        return candidate
    raise ImportError(
        f"{_MPI_SONAME} not found: install the project's environment "
        "(`make setup`), which brings LAMMPS with MPICH"
    )


def preload_mpi() -> None:
    """Load libmpi globally so that `import lammps` finds it; call it just
    before that import (loading it twice is harmless)."""
    ctypes.CDLL(str(mpi_library_dir() / _MPI_SONAME), mode=ctypes.RTLD_GLOBAL)


def lammps_binary() -> Path:
    import importlib.util

    spec = importlib.util.find_spec("lammps")
    if spec is None or spec.origin is None:
        raise ImportError("the lammps package is not installed")
    return Path(spec.origin).parent / "lmp"


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    lib = str(mpi_library_dir())
    env["LD_LIBRARY_PATH"] = lib + (
        ":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else ""
    )
    # parallelism is MPI ranks only; Snakemake sets OMP_NUM_THREADS to the rule's
    # threads, which on top of as many ranks would oversubscribe the cores
    env["OMP_NUM_THREADS"] = "1"
    return env


# every run's LAMMPS log, beside its outputs
LAMMPS_LOG = "log.lammps"

# the launcher of MPI runs on a workstation: MPICH's, from the wheel
LOCAL_LAUNCHER = "mpiexec"


def lammps_command(
    deck: Path, log: Path | None, ranks: int = 1, launcher: str = LOCAL_LAUNCHER
) -> list[str]:
    """`lmp` for one rank; under the environment's MPICH mpiexec for more, or
    under any other launcher (a cluster's `srun`) as `launcher -n ranks lmp`.
    With no `log` LAMMPS writes none unless the deck opens one itself."""
    log_arg = "none" if log is None else str(log)
    cmd = [str(lammps_binary()), "-in", str(deck), "-log", log_arg, "-screen", "none", "-nocite"]
    if launcher == LOCAL_LAUNCHER:
        if ranks > 1:
            cmd = [str(Path(sys.prefix) / "bin" / "mpiexec"), "-n", str(ranks), *cmd]
        return cmd
    return [*launcher.split(), "-n", str(ranks), *cmd]


def run_lammps(
    deck: Path | str,
    log: Path | str,
    ranks: int = 1,
    cwd: Path | str | None = None,
    launcher: str = LOCAL_LAUNCHER,
) -> None:
    """Run a LAMMPS input deck; on failure raise LammpsError with the ERROR
    lines LAMMPS wrote to its log (which stays in place for the rule's log)."""
    deck, log = Path(deck).resolve(), Path(log).resolve()
    proc = subprocess.run(
        lammps_command(deck, log, ranks, launcher),
        cwd=cwd or deck.parent,
        env=_child_env(),
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise LammpsError(_failure_message(log, proc, deck))


def _failure_message(log: Path, proc: subprocess.CompletedProcess, deck: Path) -> str:
    text = log.read_text(errors="replace") if log.exists() else ""
    text += "\n" + proc.stdout + "\n" + proc.stderr
    errors = [ln.strip() for ln in text.splitlines() if re.match(r"\s*ERROR", ln)]
    last_input = [ln.strip() for ln in text.splitlines() if ln.startswith("Last input line")]
    detail = "\n".join(dict.fromkeys(errors + last_input[-1:])) or proc.stderr.strip()[-2000:]
    return f"LAMMPS failed on {deck} (exit {proc.returncode}); log {log}:\n{detail}"


def loop_stats(log: Path) -> dict:
    """Steps and wall time summed over the runs in a LAMMPS log (a run in
    segments writes one per segment); atoms and ranks of the last."""
    text = Path(log).read_text()
    loops = re.findall(
        r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text
    )
    if not loops:
        raise ValueError(f"{log}: no completed LAMMPS run")
    seconds = sum(float(loop[0]) for loop in loops)
    steps = sum(int(loop[2]) for loop in loops)
    _, procs, _, atoms = loops[-1]
    return {
        "wall_seconds": seconds,
        "ranks": int(procs),
        "steps": steps,
        "atoms": int(atoms),
        "atom_steps_per_second": int(atoms) * steps / seconds if seconds > 0 else float("nan"),
    }


def thermo_values(log: Path, column: str) -> list[float]:
    """Every value of a thermo column in a LAMMPS log, in order over its
    finished runs (lammps.formats.LogFile reads them)."""
    values = [v for run in LogFile(str(log)).runs if column in run for v in run[column]]
    if not values:
        raise ValueError(f"{log}: no thermo column {column}")
    return values


def last_thermo_value(log: Path, column: str) -> float:
    """The last value of a thermo column in a LAMMPS log."""
    return thermo_values(log, column)[-1]


def lammps_version() -> int:
    """The LAMMPS library's version (20250722 for 22 Jul 2025): part of a
    checkpointed run's identity, since a restart is read by the version that
    continues it."""
    preload_mpi()
    import lammps

    return int(lammps.__version__)


def lammps_instance():
    """An in-process LAMMPS that writes neither log nor screen output."""
    preload_mpi()
    from lammps import lammps

    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def check_molecule_file(path: Path | str) -> None:
    """Let LAMMPS itself read a molecule file, in-process; raise LammpsError
    with LAMMPS's message and the file's name if it refuses it."""
    lmp = lammps_instance()
    try:
        lmp.commands_list(
            [
                "units si",
                "atom_style sphere",
                "region box block -1 1 -1 1 -1 1 units box",
                "create_box 1 box",
                f"molecule check {Path(path).resolve()}",
            ]
        )
    except Exception as err:  # the lammps module raises a bare Exception
        raise LammpsError(f"{path}: LAMMPS rejects the molecule file: {err}") from err
    finally:
        lmp.close()
