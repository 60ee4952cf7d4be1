#!/usr/bin/env bash
# A one-node Slurm on this machine, for `make test-cluster`: munge, MariaDB,
# slurmdbd, slurmctld and slurmd, started as plain daemons (no systemd, as in a
# container), with the account and partition tests/test_cluster.py gives its
# copy of the workflow's Slurm profile.
#
#   tests/cluster/slurm.sh start   install what is missing, start what is not running
#   tests/cluster/slurm.sh stop    end the daemons this script started (by their pids)
#
# The daemons' state and logs live in $POWDERBED_SLURM_DIR (default .slurm in
# the checkout, git-ignored). The configuration must be Slurm's default
# /etc/slurm/slurm.conf: the executor's job step drops SLURM_CONF from the
# environment of the job it starts, so a job's own srun would not find another.
# A slurm.conf this script did not write is never overwritten. Run as root: the
# packages and the daemons need it.
# The accounting database is needed because snakemake-executor-plugin-slurm
# polls jobs with sacct.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
DIR="${POWDERBED_SLURM_DIR:-$ROOT/.slurm}"
ACCOUNT=powderbed-test
PARTITION=powderbed
CLUSTER=powderbed
DB_PORT="${POWDERBED_SLURM_DB_PORT:-3316}"
DB_PASS=powderbed-slurm
PACKAGES=(slurm-wlm slurmdbd munge mariadb-server)
NODE="$(hostname -s)"
ETC=/etc/slurm
MARK="# written by powderbed's tests/cluster/slurm.sh"

log() { echo "slurm.sh: $*" >&2; }

running() { # pidfile -> is its process alive?
    [[ -s "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null
}

wait_for() { # seconds, description, command...
    local seconds=$1 what=$2
    shift 2
    for ((i = 0; i < seconds * 2; i++)); do
        if "$@" >/dev/null 2>&1; then return 0; fi
        sleep 0.5
    done
    log "gave up after ${seconds} s waiting for $what; logs in $DIR/log"
    tail -n 20 "$DIR"/log/*.log >&2 || true
    return 1
}

install_missing() {
    local missing=()
    for p in "${PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
    done
    if ((${#missing[@]})); then
        log "installing ${missing[*]}"
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >"$DIR/log/apt.log" 2>&1 ||
            { tail -n 20 "$DIR/log/apt.log" >&2; exit 1; }
    fi
}

# the node's size, from this machine: its cores, and its memory less 1 GiB for the daemons
write_config() {
    local cpus memory
    for f in "$ETC/slurm.conf" "$ETC/slurmdbd.conf"; do
        if [[ -e "$f" ]] && ! grep -qxF "$MARK" "$f"; then
            log "$f exists and is not this script's: a real cluster's configuration is not overwritten"
            exit 1
        fi
    done
    cpus="$(nproc)"
    memory="$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024))"
    mkdir -p "$ETC"
    cat >"$ETC/slurm.conf" <<EOF
$MARK
ClusterName=$CLUSTER
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
# no cgroups in a container: processes are tracked by their parent pids
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# Slurm's own default: the profile must ask srun for PMI-2 itself, as it must on
# a cluster whose default is none or pmix
MpiDefault=none
SchedulerType=sched/backfill
# these jobs take seconds: schedule and backfill every few seconds, not every 30-60
SchedulerParameters=bf_interval=5,sched_min_interval=1000000
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=$NODE
# a job naming no known account is refused, as on a production cluster
AccountingStorageEnforce=associations,limits
# sacct shows each job's comment, where the executor names the job's rule
AccountingStoreFlags=job_comment
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=5
ReturnToService=2
SlurmdTimeout=60
MinJobAge=600
NodeName=$NODE CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
    cat >"$ETC/slurmdbd.conf" <<EOF
$MARK
AuthType=auth/munge
DbdHost=$NODE
SlurmUser=root
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=$DB_PASS
StorageLoc=slurm_acct_db
EOF
    chmod 600 "$ETC/slurmdbd.conf"
}

start_munge() {
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi # the machine's own
    [[ -s /etc/munge/munge.key ]] || { log "no /etc/munge/munge.key"; exit 1; }
    mkdir -p /run/munge "$DIR/munge" && chown munge:munge /run/munge "$DIR/munge"
    # munged runs as munge and detaches; its pid file says which process to stop
    runuser -u munge -- /usr/sbin/munged --pid-file="$DIR/munge/munged.pid" \
        --log-file="$DIR/munge/munged.log"
    wait_for 20 munge sh -c 'munge -n | unmunge'
}

start_mariadb() {
    running "$DIR/run/mariadb.pid" && return
    if [[ ! -d "$DIR/mysql/mysql" ]]; then
        mariadb-install-db --user=root --datadir="$DIR/mysql" --auth-root-authentication-method=socket \
            >"$DIR/log/mariadb-install.log" 2>&1
    fi
    nohup /usr/sbin/mariadbd --user=root --datadir="$DIR/mysql" --port="$DB_PORT" \
        --bind-address=127.0.0.1 --socket="$DIR/run/mariadb.sock" \
        --pid-file="$DIR/run/mariadb.pid" --log-error="$DIR/log/mariadb.log" \
        --innodb-buffer-pool-size=64M >/dev/null 2>&1 &
    wait_for 60 MariaDB mariadb --socket="$DIR/run/mariadb.sock" -e "select 1"
    mariadb --socket="$DIR/run/mariadb.sock" <<EOF
CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY '$DB_PASS';
CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY '$DB_PASS';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
EOF
}

start_slurmdbd() {
    running "$DIR/run/slurmdbd.pid" && return
    /usr/sbin/slurmdbd
    wait_for 60 slurmdbd sacctmgr -n list cluster
    sacctmgr -i -Q add cluster "$CLUSTER" >/dev/null 2>&1 || true
    sacctmgr -n list cluster format=cluster | grep -qw "$CLUSTER"
    sacctmgr -i -Q add account "$ACCOUNT" Cluster="$CLUSTER" Description="powderbed tests" \
        Organization=powderbed >/dev/null 2>&1 || true
    sacctmgr -i -Q add user "$(id -un)" Account="$ACCOUNT" Cluster="$CLUSTER" >/dev/null 2>&1 || true
    sacctmgr -n -s list user "$(id -un)" format=account%64 | grep -qw "$ACCOUNT"
}

start_slurm() {
    running "$DIR/run/slurmctld.pid" || /usr/sbin/slurmctld
    wait_for 60 slurmctld scontrol ping
    running "$DIR/run/slurmd.pid" || /usr/sbin/slurmd -N "$NODE"
    wait_for 60 "the node to be idle" sh -c "sinfo -h -n '$NODE' -o '%T' | grep -qx idle"
}

start() {
    mkdir -p "$DIR"/{state,spool,run,log}
    install_missing
    write_config
    start_munge
    start_mariadb
    start_slurmdbd
    start_slurm
    log "up: partition $PARTITION, account $ACCOUNT, node $NODE ($(sinfo -h -o '%c CPUs, %m MB'))"
}

stop() { # the daemons in the reverse order of their start, each by the pid it wrote
    for pidfile in "$DIR"/run/{slurmd,slurmctld,slurmdbd,mariadb}.pid "$DIR/munge/munged.pid"; do
        local daemon
        daemon="$(basename "$pidfile" .pid)"
        if running "$pidfile"; then
            local pid
            pid="$(cat "$pidfile")"
            kill "$pid"
            for ((i = 0; i < 60; i++)); do # 30 s to end, then killed
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.5
            done
            if kill -0 "$pid" 2>/dev/null; then kill -9 "$pid"; fi
            log "stopped $daemon ($pid)"
        fi
        rm -f "$pidfile"
    done
}

case "${1:-}" in
start) start ;;
stop) stop ;;
*)
    echo "usage: $0 start|stop" >&2
    exit 2
    ;;
esac
