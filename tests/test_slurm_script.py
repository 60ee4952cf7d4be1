"""tests/cluster/slurm.sh's refusals and its stop (issue 45, items 11-13), on a
fake machine in a tmp folder: its / (POWDERBED_SLURM_SYSROOT: /etc, a dpkg
database, the boot links), its state folder and its daemons' binaries
(POWDERBED_SLURM_SBIN: copies of sleep and sh). Nothing is installed, nothing
of this machine is changed, no Slurm is needed; the dummy daemons are real
processes, as stop and the checks see them in /proc. A few tests source the
script for one of its functions. Two need root (to give a folder to another
user) and are skipped without it."""

import hashlib
import os
import shutil
import socket
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.conftest import ROOT

SCRIPT = ROOT / "tests/cluster/slurm.sh"
MARK = "# written by powderbed's tests/cluster/slurm.sh"
# the script's DAEMONS: another Slurm, munge or MySQL
DAEMONS = {"slurmctld", "slurmd", "slurmstepd", "slurmdbd", "slurmrestd", "munged", "mysqld"}
DAEMONS |= {"mariadbd", "mysqld_safe", "mariadbd-safe"}
NOBODY = 65534
root_only = pytest.mark.skipif(os.geteuid() != 0, reason="gives a folder to another user")


@dataclass
class Machine:
    root: Path  # its /
    state: Path  # the script's state folder (not made yet)
    sbin: Path  # where its daemons' binaries are
    env: dict

    def daemon(self, name: str, *args: str, binary: str = "sleep") -> subprocess.Popen:
        """A process named `name` from a copy of `binary` in sbin (sleep
        takes `args`, or 60 s; sh is given `args` after its loop)."""
        exe = self.sbin / name
        if not exe.exists():
            shutil.copy(shutil.which(binary), exe)
        if binary == "sleep":
            command = [str(exe), *(args or ["60"])]
        else:
            command = [str(exe), "-c", "while :; do sleep 0.2; done", name, *args]
        return spawn(command)

    def pid_file(self, relative: str, pid: int) -> Path:
        path = self.state / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"{pid}\n")
        return path


PROCESSES: list[subprocess.Popen] = []


def spawn(command: list[str]) -> subprocess.Popen:
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    PROCESSES.append(proc)
    time.sleep(0.05)  # until its /proc/PID names its binary, not Python's
    return proc


@pytest.fixture(autouse=True)
def _end_dummies():
    yield
    while PROCESSES:
        proc = PROCESSES.pop()
        proc.kill()
        proc.wait()


@pytest.fixture
def machine(tmp_path) -> Machine:
    """A fake machine with nothing installed and no /etc/slurm."""
    root = tmp_path / "root"
    (root / "etc").mkdir(parents=True)
    (root / "var/lib/dpkg").mkdir(parents=True)
    (root / "var/lib/dpkg/status").write_text("")
    sbin = tmp_path / "sbin"
    sbin.mkdir()
    state = tmp_path / "state"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "POWDERBED_"))}
    env.update(
        POWDERBED_SLURM_SYSROOT=str(root),
        POWDERBED_SLURM_DIR=str(state),
        POWDERBED_SLURM_SBIN=str(sbin),
    )
    return Machine(root, state, sbin, env)


def slurm_sh(machine: Machine, *args: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", str(SCRIPT), *args],
        env={**machine.env, **env},
        capture_output=True,
        text=True,
        timeout=60,
    )


def sourced(machine: Machine, commands: str) -> subprocess.CompletedProcess:
    """`commands` run after sourcing the script (its functions, its settings)."""
    return subprocess.run(
        ["bash", "-c", f'source "{SCRIPT}" && {commands}'],
        env=machine.env,
        capture_output=True,
        text=True,
        timeout=60,
    )


def refusals(proc: subprocess.CompletedProcess) -> list[str]:
    return [line for line in proc.stderr.splitlines() if "refused:" in line]


def alive(proc: subprocess.Popen) -> bool:
    return proc.poll() is None


def machine_runs_a_daemon() -> str:
    """A daemon of this (real) machine the checks refuse, if any."""
    for comm in Path("/proc").glob("[0-9]*/comm"):
        try:
            name = comm.read_text().strip()
        except OSError:
            continue
        if name in DAEMONS:
            return f"{name} (pid {comm.parent.name})"
    return ""


def needs_a_clean_machine():
    daemon = machine_runs_a_daemon()
    if daemon:
        pytest.skip(f"this machine runs {daemon}: check refuses it whatever the fake machine holds")
    addresses = {a[4][0] for a in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET)}
    if not all(a.startswith("127.") for a in addresses) and os.geteuid() != 0:
        pytest.skip(
            f"this machine's name resolves to {addresses}: the daemons would need a namespace"
        )


# --- item 11: root on a tree someone else can write -----------------------------


@pytest.mark.parametrize(
    "daemon, pid_file",
    [
        ("slurmd", "run/slurmd.pid"),
        ("slurmctld", "run/slurmctld.pid"),
        ("slurmdbd", "run/slurmdbd.pid"),
        ("munged", "munge/munged.pid"),
        ("mariadbd", "mysql/mariadb.pid"),
    ],
)
def test_stop_kills_no_process_a_pid_file_names_but_the_daemon(machine, daemon, pid_file):
    machine.state.mkdir()
    other = spawn(["sleep", "60"])
    machine.pid_file(pid_file, other.pid)
    proc = slurm_sh(machine, "stop")
    assert alive(other)
    assert proc.returncode == 1
    assert f"pid {other.pid} in {machine.state / pid_file} is not this script's {daemon}" in (
        proc.stderr
    )


def test_stop_ends_the_daemon_its_pid_file_names(machine):
    machine.state.mkdir()
    slurmd = machine.daemon("slurmd")
    pid_file = machine.pid_file("run/slurmd.pid", slurmd.pid)
    proc = slurm_sh(machine, "stop")
    assert proc.returncode == 0, proc.stderr
    slurmd.wait(timeout=10)
    assert f"stopped slurmd ({slurmd.pid})" in proc.stderr
    assert not pid_file.exists()


def test_stop_ends_munged_only_if_it_was_given_that_pid_file(machine):
    machine.state.mkdir()
    pid_file = machine.state / "munge/munged.pid"
    other = machine.daemon("munged", "--pid-file=/run/munge/munged.pid", binary="sh")
    machine.pid_file("munge/munged.pid", other.pid)
    assert slurm_sh(machine, "stop").returncode == 1
    assert alive(other)
    ours = machine.daemon("munged", f"--pid-file={pid_file}", binary="sh")
    machine.pid_file("munge/munged.pid", ours.pid)
    proc = slurm_sh(machine, "stop")
    assert proc.returncode == 0, proc.stderr
    ours.wait(timeout=10)
    assert alive(other)


def test_stop_reads_no_pid_file_through_a_symlink(machine, tmp_path):
    machine.state.mkdir()
    slurmd = machine.daemon("slurmd")
    elsewhere = tmp_path / "pid"
    elsewhere.write_text(f"{slurmd.pid}\n")
    (machine.state / "run").mkdir()
    (machine.state / "run/slurmd.pid").symlink_to(elsewhere)
    proc = slurm_sh(machine, "stop")
    assert proc.returncode == 1 and "is a symlink or not a file" in proc.stderr
    assert alive(slurmd)


def test_stop_reads_nothing_in_a_state_folder_reached_through_a_symlink(machine, tmp_path):
    real = tmp_path / "elsewhere"
    (real / "run").mkdir(parents=True)
    slurmd = machine.daemon("slurmd")
    (real / "run/slurmd.pid").write_text(f"{slurmd.pid}\n")
    machine.state.symlink_to(real)
    proc = slurm_sh(machine, "stop")
    assert proc.returncode == 1 and "nothing killed" in proc.stderr
    assert alive(slurmd)


def test_a_state_folder_reached_through_a_symlink_is_refused(machine, tmp_path):
    (tmp_path / "elsewhere").mkdir()
    machine.state.symlink_to(tmp_path / "elsewhere")
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert f"state folder: {machine.state} is reached through a symlink" in proc.stderr


@pytest.mark.parametrize("where", ["the folder", "its parent"])
def test_a_state_folder_others_can_write_to_is_refused(machine, where):
    parent = machine.state.parent / "shared"
    machine.state = parent / "state"
    machine.env["POWDERBED_SLURM_DIR"] = str(machine.state)
    machine.state.mkdir(parents=True)
    (machine.state if where == "the folder" else parent).chmod(0o777)
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert "can be written by others (mode 777)" in proc.stderr


def test_a_state_folder_in_a_sticky_folder_is_accepted(machine):
    needs_a_clean_machine()
    parent = machine.state.parent / "tmp"
    parent.mkdir()
    parent.chmod(0o1777)
    proc = slurm_sh(machine, "check", POWDERBED_SLURM_DIR=str(parent / "state"))
    assert proc.returncode == 0, proc.stderr


@root_only
@pytest.mark.parametrize("whose", ["the folder", "its parent"])
def test_a_state_folder_owned_by_another_user_is_refused(machine, whose):
    machine.state.mkdir()
    os.chown(machine.state if whose == "the folder" else machine.state.parent, NOBODY, NOBODY)
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert "is owned by" in proc.stderr and "state folder:" in proc.stderr


def test_the_state_folder_is_made_private_and_each_start_has_a_fresh_one(machine, tmp_path):
    """What the checkout's owner could have seeded before (a datadir for a
    root mariadbd, a log that is a symlink) is gone, not used."""
    victim = tmp_path / "victim"
    victim.write_text("untouched\n")
    seeded = machine.state / "mysql/data/mysql"
    seeded.mkdir(parents=True)
    (seeded / "user.MYD").write_text("a user of theirs")
    (machine.state / "log").mkdir()
    (machine.state / "log/apt.log").symlink_to(victim)
    proc = sourced(machine, "make_state_dir && clean_state && echo x >$DIR/log/apt.log")
    assert proc.returncode == 0, proc.stderr
    assert not (machine.state / "mysql").exists()
    assert victim.read_text() == "untouched\n"
    assert oct(machine.state.stat().st_mode & 0o7777) == "0o711"
    for folder in ("state", "spool", "run", "log"):
        assert oct((machine.state / folder).stat().st_mode & 0o7777) == "0o700", folder


def test_a_new_state_folder_is_made_private(machine):
    proc = sourced(machine, "make_state_dir && clean_state")
    assert proc.returncode == 0, proc.stderr
    assert machine.state.stat().st_uid == os.geteuid()
    assert oct(machine.state.stat().st_mode & 0o7777) == "0o711"


def test_a_config_is_never_written_through_a_symlink(machine, tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("untouched\n")
    etc = machine.root / "etc/slurm"
    etc.mkdir()
    (etc / "slurmdbd.conf").symlink_to(victim)
    proc = sourced(machine, 'echo secret | write_file "$ETC/slurmdbd.conf" 600')
    assert proc.returncode == 1 and "is a symlink or not a file: not written" in proc.stderr
    assert victim.read_text() == "untouched\n"


# --- item 12: changes to the machine, and the ones it leaves --------------------


@pytest.mark.parametrize(
    "daemon", ["slurmctld", "slurmd", "slurmdbd", "munged", "mariadbd", "mysqld"]
)
def test_check_refuses_while_a_daemon_of_another_slurm_munge_or_mysql_runs(machine, daemon):
    proc_ = machine.daemon(daemon)
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert f"refused: {daemon} is running (pid {proc_.pid}: {machine.sbin / daemon} 60)" in (
        proc.stderr
    )


@pytest.mark.parametrize(
    "path",
    [
        "etc/slurm/slurm.conf",
        "etc/slurm/slurmdbd.conf",
        "etc/slurm/cgroup.conf",
        "etc/slurm-llnl/slurm.conf",
        "var/spool/slurmd/conf-cache/slurm.conf",
        "var/lib/slurm/slurmd/conf-cache/slurm.conf",
    ],
)
def test_check_refuses_a_slurm_config_it_did_not_write(machine, path):
    (machine.root / path).parent.mkdir(parents=True)
    (machine.root / path).write_text("ClusterName=production\n")
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert f"slurm.sh: refused: {machine.root / path} exists and is not this script's" in (
        refusals(proc)
    )


def test_check_accepts_a_packages_config_file_as_shipped_and_no_other(machine):
    """slurm-wlm-basic-plugins puts /etc/slurm/plugstack.conf there: as
    shipped (its md5 in dpkg's Conffiles), it is no cluster's."""
    shipped = "include /etc/slurm/plugstack.conf.d/*.conf\n"
    (machine.root / "var/lib/dpkg/status").write_text(
        "Package: slurm-wlm-basic-plugins\nStatus: install ok installed\nVersion: 1\n"
        "Architecture: amd64\nConffiles:\n"
        f" /etc/slurm/plugstack.conf {hashlib.md5(shipped.encode()).hexdigest()}\n"
    )
    plugstack = machine.root / "etc/slurm/plugstack.conf"
    plugstack.parent.mkdir()
    plugstack.write_text(shipped)
    assert not [r for r in refusals(slurm_sh(machine, "check")) if "plugstack" in r]
    plugstack.write_text(shipped + "required /opt/site/spank.so\n")
    assert f"slurm.sh: refused: {plugstack} exists and is not this script's" in refusals(
        slurm_sh(machine, "check")
    )


def test_check_refuses_a_configless_nodes_link(machine):
    (machine.root / "run/slurm").mkdir(parents=True)
    (machine.root / "run/slurm/conf").symlink_to("/var/spool/slurmd/conf-cache")
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert f"{machine.root / 'run/slurm/conf'} exists: a symlink to" in proc.stderr


def test_check_refuses_a_configless_slurmd_default(machine):
    (machine.root / "etc/default").mkdir()
    (machine.root / "etc/default/slurmd").write_text('SLURMD_OPTIONS="--conf-server ctl1"\n')
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1 and "starts slurmd configless (--conf-server)" in proc.stderr


@pytest.mark.parametrize("variable", ["SLURM_CONF", "SLURM_CONF_SERVER"])
def test_check_refuses_a_slurm_config_named_in_the_environment(machine, tmp_path, variable):
    conf = tmp_path / "production.conf"
    conf.write_text("ClusterName=production\n")
    proc = slurm_sh(machine, "check", **{variable: str(conf)})
    assert proc.returncode == 1
    assert f"refused: {variable} is set ({conf}" in proc.stderr


def test_check_accepts_its_own_configs_and_a_clean_machine(machine):
    needs_a_clean_machine()
    assert slurm_sh(machine, "check").returncode == 0
    etc = machine.root / "etc/slurm"
    etc.mkdir()
    for name in ("slurm.conf", "slurmdbd.conf"):
        (etc / name).write_text(f"{MARK}\nClusterName=powderbed\n")
    proc = slurm_sh(machine, "check", SLURM_CONF=str(etc / "slurm.conf"))
    assert proc.returncode == 0, proc.stderr
    assert "checks passed" in proc.stderr


def dpkg_status(machine: Machine, *packages: tuple[str, str]) -> None:
    """The fake machine's dpkg database: these (name, provides) installed."""
    entries = [
        f"Package: {name}\nStatus: install ok installed\nVersion: 1\nArchitecture: amd64\n"
        + (f"Provides: {provides}\n" if provides else "")
        for name, provides in packages
    ]
    (machine.root / "var/lib/dpkg/status").write_text("\n".join(entries))


@pytest.mark.parametrize(
    "server",
    [
        ("mysql-server-8.0", "virtual-mysql-server"),
        ("percona-server-server", ""),
        ("mysql-community-server", ""),
        ("another-sql-server", "virtual-mysql-server-core, virtual-mysql-server"),
    ],
)
def test_check_refuses_to_install_mariadb_where_another_mysql_server_is(machine, server):
    dpkg_status(machine, server)
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert (
        f"another MySQL server is installed ({server[0]}): installing mariadb-server would remove it"
        in proc.stderr
    )


def test_check_does_not_refuse_a_mysql_server_when_nothing_is_to_be_installed(machine):
    needs_a_clean_machine()
    packages = ["slurm-wlm", "slurmdbd", "munge", "mariadb-server"]
    dpkg_status(machine, *[(p, "") for p in packages], ("mysql-server-8.0", "virtual-mysql-server"))
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 0, proc.stderr


def test_check_refuses_a_policy_rc_d_that_lets_the_install_start_services(machine):
    policy = machine.root / "usr/sbin/policy-rc.d"
    policy.parent.mkdir(parents=True)
    policy.write_text("#!/bin/sh\nexit 0\n")
    policy.chmod(0o755)
    proc = slurm_sh(machine, "check")
    assert proc.returncode == 1
    assert f"{policy} lets the install start services (it exits 0" in proc.stderr
    policy.write_text("#!/bin/sh\nexit 101\n")  # as Docker's images have it
    assert not [r for r in refusals(slurm_sh(machine, "check")) if "policy-rc.d" in r]


def test_the_install_runs_under_a_policy_that_starts_nothing_and_is_removed_after(machine):
    policy = machine.root / "usr/sbin/policy-rc.d"
    policy.parent.mkdir(parents=True)
    proc = sourced(
        machine,
        'deny_service_starts && { "$SYSROOT/usr/sbin/policy-rc.d" munge start || echo "rc=$?"; }'
        " && allow_service_starts",
    )
    assert "rc=101" in proc.stdout, proc.stderr
    assert not policy.exists()
    policy.write_text("#!/bin/sh\nexit 101\n")  # the machine's own stays
    sourced(machine, "deny_service_starts && allow_service_starts")
    assert policy.read_text() == "#!/bin/sh\nexit 101\n"


def test_stop_removes_the_configs_it_wrote_and_no_other(machine):
    etc = machine.root / "etc/slurm"
    etc.mkdir()
    (etc / "slurm.conf").write_text(f"{MARK}\nClusterName=powderbed\n")
    (etc / "slurmdbd.conf").write_text("StoragePass=theirs\n")
    proc = slurm_sh(machine, "stop")
    assert not (etc / "slurm.conf").exists()
    assert (etc / "slurmdbd.conf").read_text() == "StoragePass=theirs\n"
    assert f"{etc / 'slurmdbd.conf'} is not this script's: left" in proc.stderr


def test_stop_disables_the_services_the_install_enabled_and_no_other(machine):
    """As Debian's postinsts enable them: update-rc.d's S links in rc2-5.d (and
    K links elsewhere), deb-systemd-helper's wants links and aliases."""
    etc = machine.root / "etc"

    def link(path: str, target: str = "../init.d/x") -> Path:
        (etc / path).parent.mkdir(parents=True, exist_ok=True)
        (etc / path).symlink_to(target)
        return etc / path

    theirs = [link("rc2.d/S01postgresql"), link("systemd/system/multi-user.target.wants/e.service")]
    machine.state.mkdir()
    assert sourced(machine, 'links >"$DIR/before"').returncode == 0
    installed = [
        link("rc2.d/S01munge"),
        link("rc5.d/S02slurmd"),
        link("rc0.d/K01munge"),
        link("systemd/system/multi-user.target.wants/munge.service", "/lib/systemd/x"),
        link("systemd/system/mysql.service", "/lib/systemd/system/mariadb.service"),
    ]
    assert sourced(machine, 'record_enabled "$DIR/before"').returncode == 0
    proc = slurm_sh(machine, "stop")
    assert proc.returncode == 0, proc.stderr
    assert all(p.is_symlink() for p in theirs)
    assert [p.is_symlink() for p in installed] == [False, False, True, False, False]
    assert (etc / "rc2.d/K01munge").is_symlink() and (etc / "rc5.d/K02slurmd").is_symlink()
    assert f"disabled {installed[0]} (enabled by the install)" in proc.stderr


# --- item 13: the network, and the database's password --------------------------


def written_configs(machine: Machine) -> tuple[dict, dict]:
    proc = sourced(machine, "make_state_dir && clean_state && new_password && write_config")
    assert proc.returncode == 0, proc.stderr
    etc = machine.root / "etc/slurm"
    return tuple(
        dict(
            line.split("=", 1)
            for line in (etc / name).read_text().splitlines()
            if "=" in line and not line.startswith("#")
        )
        for name in ("slurm.conf", "slurmdbd.conf")
    )


def test_the_daemons_listen_on_loopback_only(machine):
    slurm, slurmdbd = written_configs(machine)
    assert slurm["SlurmctldHost"] == "localhost(127.0.0.1)"
    assert set(slurm["CommunicationParameters"].split(",")) >= {"NoCtldInAddrAny", "NoInAddrAny"}
    assert "NodeAddr=127.0.0.1" in slurm["NodeName"]
    assert slurm["AccountingStorageHost"] == "localhost"
    assert slurmdbd["DbdHost"] == "localhost" and slurmdbd["DbdAddr"] == "127.0.0.1"
    assert slurmdbd["CommunicationParameters"] == "NoInAddrAny"
    assert slurmdbd["StorageHost"] == "127.0.0.1"


@pytest.mark.parametrize(
    "name, loopback", [("localhost", True), ("127.0.0.1", True), ("192.0.2.1", False)]
)
def test_a_host_name_binds_the_daemons_to_loopback_only_if_all_its_addresses_are(
    machine, name, loopback
):
    assert (sourced(machine, f"only_loopback {name}").returncode == 0) == loopback


def test_the_database_password_is_new_at_each_start_and_kept_from_others(machine):
    first = written_configs(machine)[1]["StoragePass"]
    second = written_configs(machine)[1]["StoragePass"]
    assert first != second and len(first) >= 20
    assert first not in SCRIPT.read_text()
    assert (machine.state / "db.pass").read_text() == second
    assert oct((machine.state / "db.pass").stat().st_mode & 0o777) == "0o600"
    etc = machine.root / "etc/slurm"
    assert oct((etc / "slurmdbd.conf").stat().st_mode & 0o777) == "0o600"
    assert oct((etc / "slurm.conf").stat().st_mode & 0o777) == "0o644"


def test_slurmdbd_conf_is_never_readable_by_others_whatever_the_umask(machine):
    """Each config is written into a new mktemp file (0600) and renamed over
    its name once its mode is set, not opened and chmodded after."""
    proc = sourced(machine, "umask 000 && make_state_dir && clean_state && new_password")
    assert proc.returncode == 0, proc.stderr
    proc = sourced(
        machine,
        'umask 000; write_config; ls "$ETC"; stat -c "%a %n" "$ETC"/slurmdbd.conf "$DIR/db.pass"',
    )
    assert proc.returncode == 0, proc.stderr
    modes = proc.stdout.split()
    assert modes[-4] == "600" and modes[-2] == "600"
    assert sorted(p.name for p in (machine.root / "etc/slurm").iterdir()) == [
        "slurm.conf",
        "slurmdbd.conf",
    ]
