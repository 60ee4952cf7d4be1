"""Snakemake as the workflow tests run it: a whole config in a work
directory, in a process of its own, and the job counts of a dry run."""

import atexit
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

from powderbed.config import blade_runs
from powderbed.prepare import load_config
from tests.conftest import ROOT, TEST_CONFIG

PYTHON_M_SNAKEMAKE = [sys.executable, "-m", "snakemake"]
SNAKEMAKE_COMMAND = [*PYTHON_M_SNAKEMAKE, "--snakefile", str(ROOT / "Snakefile")]
# the tests pass whole configs (TEST_CONFIG, or one merged from the overlays):
# each replaces the default the Snakefile would merge it over
SNAKEMAKE = [*SNAKEMAKE_COMMAND, "--replace-workflow-config"]
# the paper's scale as Snakemake builds it: its overlay over the default
PAPER_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/paper.yaml")
# the paper's Fig. 6 grid on the default scene: its overlay over the default
GRID_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/grid.yaml")
# the scene study at its full extent (192 D): its overlay over the default
SCENE_STUDY_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/scene_study.yaml")
# the rod sweep's runs: every blade (the sweep's rows, the straight edge at
# each V) on every rod bed
ROD_SEEDS = TEST_CONFIG["bed"]["seeds"]
ROD_RUNS = len(blade_runs(TEST_CONFIG)) * len(ROD_SEEDS)


def snakemake(
    workdir: Path, config: dict, *args: str, env: dict | None = None
) -> subprocess.CompletedProcess:
    """`python -m snakemake` on `config` in `workdir`; in another
    environment (`env`: another package on PYTHONPATH) a fresh interpreter,
    else a fork of one that has imported Snakemake already (FORK_SERVER)."""
    path = workdir / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    cmd = [*SNAKEMAKE, "--directory", str(workdir), "--configfile", str(path), *args]
    if env is not None:
        return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env)
    return forked(cmd)


# A Snakemake start spends most of its 2.5 s importing Snakemake and the
# libraries the Snakefile's modules use (numpy, pandas, scipy, trimesh), the
# same in every test. This process imports them once; each request runs
# Snakemake's own entry point in a fork of it: a process of its own, its
# modules as a fresh start leaves them. The package is not imported here, so
# each fork imports it as it stands. Forking is safe: this process has no
# other thread.
FORK_SERVER = """
import json, os, sys, traceback
import snakemake.cli, snakemake.script
import numpy, pandas, scipy.integrate, scipy.spatial, scipy.stats, trimesh, yaml

for line in sys.stdin:
    request = json.loads(line)
    pid = os.fork()
    if pid == 0:
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        for fd, name in ((1, "stdout"), (2, "stderr")):
            os.dup2(os.open(request[name], os.O_WRONLY | os.O_CREAT | os.O_TRUNC), fd)
        sys.argv = request["argv"]
        code = 1
        try:
            snakemake.cli.main()
        except SystemExit as end:
            code = end.code if isinstance(end.code, int) else int(end.code is not None)
        except BaseException:
            traceback.print_exc()
        sys.exit(code)  # the interpreter's own exit: atexit (the package's cache), flushes
    _, status = os.waitpid(pid, 0)
    print(os.waitstatus_to_exitcode(status), flush=True)
"""
_server: list[subprocess.Popen] = []


def forked(cmd: list[str], cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """`cmd` (SNAKEMAKE and its arguments) run by FORK_SERVER in `cwd`."""
    if not _server:
        server = subprocess.Popen(
            [sys.executable, "-c", FORK_SERVER],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            cwd=ROOT,
        )
        atexit.register(server.communicate)
        _server.append(server)
    server = _server[0]
    with tempfile.TemporaryDirectory() as tmp:
        out, err = Path(tmp, "stdout"), Path(tmp, "stderr")
        request = {
            "argv": ["snakemake", *cmd[len(PYTHON_M_SNAKEMAKE) :]],
            "cwd": str(cwd),
            "env": dict(os.environ),
            "stdout": str(out),
            "stderr": str(err),
        }
        try:
            server.stdin.write(json.dumps(request) + "\n")
            server.stdin.flush()
            line = server.stdout.readline()
        except BrokenPipeError:
            line = ""
        if not line:  # the server itself ended: say so, not a broken pipe or int("")
            raise RuntimeError(f"the fork server ended (exit {server.wait()}) running {cmd}")
        code = int(line)
        return subprocess.CompletedProcess(cmd, code, out.read_text(), err.read_text())


def plan(
    workdir: Path, config: dict, env: dict | None = None, targets: tuple[str, ...] = ()
) -> tuple[dict[str, int], list[str]]:
    """Job counts by rule, and every output, of a dry run (`env`: of another
    environment) of `targets` (all)."""
    proc = snakemake(workdir, config, "--dry-run", "--cores", "2", *targets, env=env)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    outputs = re.findall(r"^\s+output: (.*)$", proc.stdout, re.M)
    return job_counts(proc.stdout + proc.stderr), [o for line in outputs for o in line.split(", ")]


def planned_jobs(
    workdir: Path, config: dict, env: dict | None = None, targets: tuple[str, ...] = ()
) -> dict[str, int]:
    """Job counts by rule of a dry run (`env`: of another environment) of `targets` (all)."""
    return plan(workdir, config, env, targets)[0]


def job_counts(dry_run: str) -> dict[str, int]:
    """Job counts by rule from a dry run's output ("Job stats")."""
    if "Nothing to be done" in dry_run:
        return {}
    table = dry_run.split("Job stats:")[1]
    return {m[0]: int(m[1]) for m in re.findall(r"^(\w+)\s+(\d+)$", table, re.M) if m[0] != "total"}
