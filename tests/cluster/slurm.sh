#!/usr/bin/env bash
# A one-node Slurm on this machine, for `make test-cluster`: munge, MariaDB,
# slurmdbd, slurmctld and slurmd, started as plain daemons (no systemd, as in a
# container), with the account and partition tests/test_cluster.py gives its
# copy of the workflow's Slurm profile.
#
#   tests/cluster/slurm.sh check   the refusals of start, and nothing else (no root needed)
#   tests/cluster/slurm.sh start   refuse if this machine has a Slurm, munge or MySQL of
#                                  its own; install what is missing; start everything afresh
#   tests/cluster/slurm.sh stop    end the daemons this script started, remove the
#                                  configs it wrote, disable the services the install enabled
#
# It runs as root (the packages and the daemons need it), so nothing it reads
# or runs may come from someone else: its state and logs live in a root-owned
# folder (POWDERBED_SLURM_DIR, default /var/lib/powderbed-slurm), not in the
# checkout, whose owner could swap or seed them. The configuration must be
# Slurm's default /etc/slurm/slurm.conf: the executor's job step drops
# SLURM_CONF from the environment of the job it starts, so a job's own srun
# would not find another. The accounting database is needed because
# snakemake-executor-plugin-slurm polls jobs with sacct.
#
# The tests (tests/test_slurm_script.py) run `check` and `stop` on a fake
# machine (POWDERBED_SLURM_SYSROOT, POWDERBED_SLURM_SBIN) and source this file
# for its functions.
set -euo pipefail
umask 077 # what this script makes is root's alone until it says otherwise

SYSROOT="${POWDERBED_SLURM_SYSROOT:-}" # the tests' fake machine; "" is this one
DIR="${POWDERBED_SLURM_DIR:-/var/lib/powderbed-slurm}"
SBIN="${POWDERBED_SLURM_SBIN:-/usr/sbin}"
ETC="$SYSROOT/etc/slurm"
ACCOUNT=powderbed-test
PARTITION=powderbed
CLUSTER=powderbed
DB_PORT="${POWDERBED_SLURM_DB_PORT:-3316}"
CTLD_PORT=6817
SLURMD_PORT=6818
DBD_PORT=6819
PACKAGES=(slurm-wlm slurmdbd munge mariadb-server)
# the daemons of another Slurm, munge or MySQL (by their /proc/PID/comm)
DAEMONS=(slurmctld slurmd slurmstepd slurmdbd slurmrestd munged mysqld mariadbd mysqld_safe mariadbd-safe)
# where Slurm 22.05 finds a configuration: its default folder (/etc/slurm on
# Debian since 20.11, /etc/slurm-llnl before), and a configless node's cache
# (SlurmdSpoolDir/conf-cache, default /var/spool/slurmd, Debian's
# /var/lib/slurm/slurmd) and its link /run/slurm/conf, which the commands read
CONFIG_PLACES=(/etc/slurm /etc/slurm-llnl /run/slurm/conf /var/spool/slurmd/conf-cache /var/lib/slurm/slurmd/conf-cache)
NODE="$(hostname -s)"
MARK="# written by powderbed's tests/cluster/slurm.sh"
NS=()    # what the Slurm daemons are started under (check_bind)
FOUND=() # what the checks found

log() { echo "slurm.sh: $*" >&2; }

die() {
    log "$*"
    exit 1
}

found() { FOUND+=("$*"); }

report_found() { # refuse, naming everything the checks found
    ((${#FOUND[@]})) || return 0
    local f
    for f in "${FOUND[@]}"; do log "refused: $f"; done
    exit 1
}

is_ours() { # file: a plain file whose first line (after a #! line) is this script's mark
    local first
    [[ -f $1 && ! -L $1 ]] || return 1
    { IFS= read -r first && if [[ $first == '#!'* ]]; then IFS= read -r first; fi; } <"$1" || return 1
    [[ $first == "$MARK" ]]
}

cmdline_of() { tr '\0' ' ' <"/proc/$1/cmdline" 2>/dev/null | sed 's/ $//' || true; }

alive() { # pid: a process, not a zombie waiting for its parent
    local stat
    stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
    stat="${stat##*) }"
    [[ ${stat%% *} != Z ]]
}

owner_name() { id -nu "$1" 2>/dev/null || echo "uid $1"; }

unsafe_path() { # path: prints why someone but root (or this user) could swap what it leads to
    local path="" part owner mode where
    local -a parts
    [[ $1 == /* ]] || {
        echo "$1 is not an absolute path"
        return
    }
    IFS=/ read -ra parts <<<"${1#/}"
    for part in "${parts[@]}"; do
        [[ -n $part ]] || continue
        path="$path/$part"
        if [[ -L $path ]]; then
            echo "$1 is reached through a symlink ($path -> $(readlink "$path"))"
            return
        fi
        [[ -e $path ]] || return 0 # the rest is made by this script
        read -r owner mode < <(stat -c '%u %a' "$path")
        where="$path"
        [[ $path == "${1%/}" ]] || where="$path (on the way to $1)"
        if [[ $owner != 0 && $owner != "$EUID" ]]; then
            echo "$where is owned by $(owner_name "$owner")"
            return
        fi
        # a sticky folder (/tmp) lets others add entries, not rename or remove ours
        if ((8#$mode & 8#022 && !(8#$mode & 8#1000))); then
            echo "$where can be written by others (mode $mode)"
            return
        fi
    done
}

# --- the refusals -------------------------------------------------------------

# the daemons run as root on what is in here
check_state_dir() {
    local why
    why="$(unsafe_path "$DIR")"
    if [[ -n $why ]]; then
        found "state folder: $why"
    elif [[ -e $DIR && ! -d $DIR ]]; then
        found "state folder: $DIR is not a folder"
    elif [[ -d $DIR && $(stat -c %u "$DIR") != "$EUID" ]]; then
        found "state folder: $DIR is owned by $(owner_name "$(stat -c %u "$DIR")")"
    fi
}

# another Slurm, munge or MySQL here: this one would take its ports, its munge
# socket or its /etc/slurm, or the tests would talk to it
check_daemons() {
    local f comm pid d
    for f in /proc/[0-9]*/comm; do
        IFS= read -r comm 2>/dev/null <"$f" || continue
        for d in "${DAEMONS[@]}"; do
            if [[ $comm == "$d" ]]; then
                pid=${f#/proc/}
                pid=${pid%/comm}
                found "$d is running (pid $pid: $(cmdline_of "$pid")); stop it first (if this script started it: $0 stop)"
            fi
        done
    done
}

check_ports() { # what listens where the daemons would
    local address
    command -v ss >/dev/null || return 0
    while IFS= read -r address; do
        found "something listens on $address, a port of this Slurm's"
    done < <(ss -Hltn "( sport = :$CTLD_PORT or sport = :$SLURMD_PORT or sport = :$DBD_PORT or sport = :$DB_PORT )" 2>/dev/null | awk '{print $4}')
}

conffiles() { # " path md5" of every installed package's config files
    dpkg-query --admindir="$SYSROOT/var/lib/dpkg" -W -f='${Conffiles}\n' 2>/dev/null || true
}

as_shipped() { # file conffiles: a package's own, unchanged (slurm-wlm-basic-plugins's plugstack.conf)
    local sum
    sum="$(md5sum <"$1" | cut -d' ' -f1)"
    grep -qxF " ${1#"$SYSROOT"} $sum" <<<"$2"
}

# a configuration this script did not write is a real cluster's: never
# overwritten, and never run beside
check_configs() {
    local place file why shipped
    shipped="$(conffiles)"
    for place in "${CONFIG_PLACES[@]}"; do
        place="$SYSROOT$place"
        [[ -e $place || -L $place ]] || continue
        if [[ ! -d $place ]]; then
            found "$place exists: $(if [[ -L $place ]]; then echo "a symlink to $(readlink "$place")"; else echo "not a folder"; fi)"
            continue
        fi
        while IFS= read -r -d '' file; do
            is_ours "$file" || as_shipped "$file" "$shipped" ||
                found "$file exists and is not this script's"
        done < <(find -L "$place" -mindepth 1 ! -type d -print0 2>/dev/null)
    done
    why="$(unsafe_path "$ETC")"
    [[ -z $why ]] || found "config folder: $why"
    if [[ -n ${SLURM_CONF:-} ]] && ! { [[ $SLURM_CONF == "$ETC/slurm.conf" ]] && is_ours "$SLURM_CONF"; }; then
        found "SLURM_CONF is set ($SLURM_CONF$([[ -e $SLURM_CONF ]] && echo ', a file' || true)): Slurm's commands would read it, not $ETC/slurm.conf"
    fi
    if [[ -n ${SLURM_CONF_SERVER:-} ]]; then
        found "SLURM_CONF_SERVER is set ($SLURM_CONF_SERVER): Slurm's commands would fetch that server's configuration"
    fi
    file="$SYSROOT/etc/default/slurmd"
    if [[ -f $file ]] && grep -Eq '^[^#]*--conf-server' "$file"; then
        found "$file starts slurmd configless (--conf-server): a node of a real cluster"
    fi
}

missing_packages() {
    local p
    for p in "${PACKAGES[@]}"; do
        dpkg-query --admindir="$SYSROOT/var/lib/dpkg" -W -f='${Status}' "$p" 2>/dev/null |
            grep -q "ok installed" || echo "$p"
    done
}

other_mysql_servers() { # installed packages mariadb-server conflicts with: apt-get would remove them
    dpkg-query --admindir="$SYSROOT/var/lib/dpkg" -W -f='${Package}\t${Status}\t${Provides}\n' 2>/dev/null |
        awk -F'\t' '$2 !~ / (not-installed|config-files)$/ && $1 != "mariadb-server" &&
            ($1 ~ /^(mysql-server|mysql-community-server|percona-server-server|percona-xtradb-cluster-server|mariadb-server-[0-9]|mariadb-galera-server)/ ||
             $3 ~ /(^|[ ,])virtual-mysql-server([ ,]|$)/) {print $1}'
}

check_packages() {
    local missing others policy rc=0
    mapfile -t missing < <(missing_packages)
    ((${#missing[@]})) || return 0
    if [[ " ${missing[*]} " == *" mariadb-server "* ]]; then
        others="$(other_mysql_servers | paste -sd ' ')"
        [[ -z $others ]] || found "another MySQL server is installed ($others): installing mariadb-server would remove it"
    fi
    # the install must not start what it installs (with the packages' own configs)
    policy="$SYSROOT/usr/sbin/policy-rc.d"
    if [[ -e $policy ]] && ! is_ours "$policy"; then
        "$policy" munge start >/dev/null 2>&1 || rc=$?
        ((rc == 101)) || found "$policy lets the install start services (it exits $rc for 'munge start', not 101)"
    fi
}

only_loopback() { # name: does it resolve to IPv4 loopback addresses only?
    local addresses
    addresses="$(getent ahostsv4 "$1" | awk '{print $1}' | sort -u)" || return 1
    [[ -n $addresses ]] && ! grep -qv '^127\.' <<<"$addresses"
}

# Slurm 22.05's daemons listen on every interface, or, with
# CommunicationParameters=NoInAddrAny (NoCtldInAddrAny for slurmctld), on the
# address their host name resolves to (slurm_setup_addr): that must be
# loopback, or the daemons get a host name of their own, localhost, in a UTS
# namespace. POWDERBED_SLURM_UTS=1 asks for the namespace.
check_bind() {
    NS=()
    if [[ ${POWDERBED_SLURM_UTS:-} != 1 ]] && only_loopback "$(hostname)"; then return; fi
    if unshare --uts true 2>/dev/null && only_loopback localhost; then
        NS=(unshare --uts sh -c 'hostname localhost && exec "$@"' sh)
        return
    fi
    found "this machine's name $(hostname) resolves to $(getent ahostsv4 "$(hostname)" | awk '{print $1}' | sort -u | paste -sd ' ') and no UTS namespace can be made (unshare --uts): the daemons would listen beyond 127.0.0.1"
}

checks() {
    FOUND=()
    check_state_dir
    check_daemons
    check_ports
    check_configs
    check_packages
    check_bind
    report_found
}

# --- what start does -----------------------------------------------------------

write_file() { # path mode < content: never through a symlink, never readable by others before its mode is set
    local tmp
    if [[ -L $1 || (-e $1 && ! -f $1) ]]; then die "$1 is a symlink or not a file: not written"; fi
    tmp="$(mktemp "$1.XXXXXX")" # made new, mode 0600
    cat >"$tmp"
    chmod "$2" "$tmp"
    mv -fT "$tmp" "$1" # replaces the name, follows nothing
}

make_state_dir() {
    FOUND=()
    check_state_dir
    report_found
    if [[ ! -d $DIR ]]; then
        mkdir -p "${DIR%/*}"
        mkdir -m 0711 "$DIR" # fails if something else made it since the check
    fi
    check_state_dir # what was made is what was checked
    report_found
    # root's alone but for munged and mariadbd, which run as their own users and
    # reach their own 0700 folders in here by name
    chmod 0711 "$DIR"
}

clean_state() { # each start afresh: no datadir, state or log of before (nor anything put there)
    rm -rf "${DIR:?}"/{state,spool,run,log,mysql,munge}
    mkdir -m 0700 "$DIR"/{state,spool,run,log}
}

wait_for() { # seconds, description, command...
    local seconds=$1 what=$2
    shift 2
    for ((i = 0; i < seconds * 2; i++)); do
        if "$@" >/dev/null 2>&1; then return 0; fi
        sleep 0.5
    done
    log "gave up after ${seconds} s waiting for $what; logs in $DIR/log, $DIR/mysql, $DIR/munge"
    tail -n 20 "$DIR"/log/*.log "$DIR"/mysql/*.log "$DIR"/munge/*.log >&2 || true
    return 1
}

links() { # the boot-time links of services (systemd's and sysvinit's)
    find "$SYSROOT/etc/systemd/system" "$SYSROOT"/etc/rc[0-6S].d -type l 2>/dev/null | sort || true
}

record_enabled() { # links-before: what the install enabled, kept for stop
    local link
    comm -13 "$1" <(links) | while IFS= read -r link; do
        case $link in
        */etc/systemd/system/* | */etc/rc[2-5S].d/S*) echo "$link" ;;
        esac
    done >>"$DIR/enabled-by-install"
}

# a service the install enabled would start at boot with this test's configs:
# its links go, as `systemctl disable` removes them and `update-rc.d disable`
# turns S links into K links (so that an upgrade does not enable it again)
disable_enabled() {
    local link
    [[ -f $DIR/enabled-by-install ]] || return 0
    while IFS= read -r link; do
        [[ -L $link ]] || continue
        case $link in
        */etc/systemd/system/*) rm -f "$link" ;;
        */S*) mv -f "$link" "${link%/*}/K${link##*/S}" ;;
        esac
        log "disabled $link (enabled by the install)"
    done <"$DIR/enabled-by-install"
}

allow_service_starts() {
    local policy="$SYSROOT/usr/sbin/policy-rc.d"
    if is_ours "$policy"; then rm -f "$policy"; fi
}

deny_service_starts() { # policy-rc.d exiting 101: invoke-rc.d starts nothing
    local policy="$SYSROOT/usr/sbin/policy-rc.d"
    [[ -e $policy ]] && return # checked by check_packages: it denies
    trap allow_service_starts EXIT
    printf '#!/bin/sh\n%s\nexit 101\n' "$MARK" | write_file "$policy" 755
}

install_missing() {
    local missing rc=0
    mapfile -t missing < <(missing_packages)
    ((${#missing[@]})) || return 0
    log "installing ${missing[*]}"
    deny_service_starts
    links >"$DIR/links-before-install"
    # --no-remove: whatever else checks missed, nothing installed goes
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-remove "${missing[@]}" \
        >"$DIR/log/apt.log" 2>&1 || rc=$?
    record_enabled "$DIR/links-before-install"
    disable_enabled
    allow_service_starts
    trap - EXIT
    if ((rc)); then
        tail -n 20 "$DIR/log/apt.log" >&2
        exit 1
    fi
    FOUND=()
    check_daemons # the install started nothing
    report_found
}

new_password() { # the database's, made at each start, root's alone
    head -c 24 /dev/urandom | base64 | tr -dc 'A-Za-z0-9' | write_file "$DIR/db.pass" 600
}

# the node's size, from this machine: its cores, and its memory less 1 GiB for the daemons
write_config() {
    local cpus memory pass
    [[ -L $ETC ]] && die "$ETC is a symlink: not written through"
    [[ -d $ETC ]] || mkdir -m 0755 "$ETC"
    pass="$(cat "$DIR/db.pass")"
    cpus="$(nproc)"
    memory="$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024))"
    write_file "$ETC/slurm.conf" 644 <<EOF
$MARK
ClusterName=$CLUSTER
# localhost: slurmctld takes it for its own name; clients reach it at 127.0.0.1
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
# listen on the address of the host name (loopback: check_bind), not on every interface
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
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
AccountingStorageHost=localhost
AccountingStoragePort=$DBD_PORT
# a job naming no known account is refused, as on a production cluster
AccountingStorageEnforce=associations,limits
# sacct shows each job's comment, where the executor names the job's rule
AccountingStoreFlags=job_comment
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=5
ReturnToService=2
SlurmdTimeout=60
MinJobAge=600
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
    write_file "$ETC/slurmdbd.conf" 600 <<EOF
$MARK
AuthType=auth/munge
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=$DBD_PORT
CommunicationParameters=NoInAddrAny
SlurmUser=root
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=$pass
StorageLoc=slurm_acct_db
EOF
}

start_munge() {
    local run="$SYSROOT/run/munge" why
    [[ -s /etc/munge/munge.key ]] || die "no /etc/munge/munge.key"
    # munge's clients (and Slurm's) find munged's socket there
    why="$(unsafe_path "$run")"
    [[ -z $why ]] || die "$why"
    if [[ ! -d $run ]]; then
        install -d -o munge -g munge -m 0755 "$run"
        touch "$DIR/made-run-munge"
    fi
    install -d -o munge -g munge -m 0700 "$DIR/munge"
    # munged runs as munge and detaches; its pid file says which process to stop
    runuser -u munge -- "$SBIN/munged" --pid-file="$DIR/munge/munged.pid" \
        --log-file="$DIR/munge/munged.log"
    wait_for 20 munge sh -c 'munge -n | unmunge'
}

# as mysql, on a datadir made now (clean_state removed any before): nothing in
# it came from someone else
start_mariadb() {
    local my="$DIR/mysql"
    install -d -o mysql -g mysql -m 0700 "$my"
    mariadb-install-db --user=mysql --datadir="$my/data" --auth-root-authentication-method=socket \
        >"$DIR/log/mariadb-install.log" 2>&1 || {
        tail -n 20 "$DIR/log/mariadb-install.log" >&2
        exit 1
    }
    nohup "$SBIN/mariadbd" --user=mysql --datadir="$my/data" --port="$DB_PORT" \
        --bind-address=127.0.0.1 --socket="$my/mariadb.sock" \
        --pid-file="$my/mariadb.pid" --log-error="$my/mariadb.log" \
        --innodb-buffer-pool-size=64M >/dev/null 2>&1 &
    wait_for 60 MariaDB mariadb --socket="$my/mariadb.sock" -e "select 1"
    mariadb --socket="$my/mariadb.sock" <<EOF
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$(cat "$DIR/db.pass")';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
EOF
}

start_slurmdbd() {
    "${NS[@]}" "$SBIN/slurmdbd"
    wait_for 60 slurmdbd sacctmgr -n list cluster
    sacctmgr -i -Q add cluster "$CLUSTER" >/dev/null 2>&1 || true
    sacctmgr -n list cluster format=cluster | grep -qw "$CLUSTER"
    sacctmgr -i -Q add account "$ACCOUNT" Cluster="$CLUSTER" Description="powderbed tests" \
        Organization=powderbed >/dev/null 2>&1 || true
    sacctmgr -i -Q add user "$(id -un)" Account="$ACCOUNT" Cluster="$CLUSTER" >/dev/null 2>&1 || true
    sacctmgr -n -s list user "$(id -un)" format=account%64 | grep -qw "$ACCOUNT"
}

start_slurm() {
    "${NS[@]}" "$SBIN/slurmctld"
    wait_for 60 slurmctld scontrol ping
    "${NS[@]}" "$SBIN/slurmd" -N "$NODE"
    wait_for 60 "the node to be idle" sh -c "sinfo -h -n '$NODE' -o '%T' | grep -qx idle"
}

check_listening() { # what the daemons listen on: loopback only, or they are stopped
    local addresses
    addresses="$(ss -Hltn "( sport = :$CTLD_PORT or sport = :$SLURMD_PORT or sport = :$DBD_PORT or sport = :$DB_PORT )" |
        awk '{print $4}' | sort -u | paste -sd ' ')"
    if grep -Eqv '^(127\.[0-9.]+|\[::1\]):[0-9]+$' <(tr ' ' '\n' <<<"$addresses"); then
        log "refused: the daemons listen beyond loopback ($addresses)"
        stop || true
        exit 1
    fi
    log "listening on $addresses"
}

start() {
    ((EUID == 0)) || die "start runs as root (the packages and the daemons need it)"
    [[ -z $SYSROOT ]] || die "POWDERBED_SLURM_SYSROOT is for the checks' tests: the daemons read /etc/slurm"
    checks
    make_state_dir
    clean_state
    install_missing
    new_password
    write_config
    start_munge
    start_mariadb
    start_slurmdbd
    start_slurm
    check_listening
    log "up: partition $PARTITION, account $ACCOUNT, node $NODE ($(sinfo -h -o '%c CPUs, %m MB'))"
}

# --- what stop does ------------------------------------------------------------

is_daemon() { # name pid pidfile: is the process the daemon this script started?
    local exe arg
    exe="$(readlink "/proc/$2/exe" 2>/dev/null)" || return 1
    [[ $exe == "$(readlink -f "$SBIN/$1")" ]] || return 1
    case $1 in
    munged | mariadbd) # given its pid file: not another munged or mariadbd
        while IFS= read -r -d '' arg; do
            [[ $arg == "--pid-file=$3" ]] && return 0
        done <"/proc/$2/cmdline"
        return 1
        ;;
    esac
}

stop_daemon() { # name pidfile: end it if the pid file names that daemon
    local name=$1 pidfile=$2 pid=""
    [[ -e $pidfile || -L $pidfile ]] || return 0
    if [[ -L $pidfile || ! -f $pidfile ]]; then
        log "$pidfile is a symlink or not a file: not read, nothing killed"
        return 1
    fi
    IFS= read -r pid <"$pidfile" || true
    if [[ ! $pid =~ ^[1-9][0-9]*$ ]]; then
        log "$pidfile holds no pid ('$pid'): nothing killed"
        return 1
    fi
    if ! alive "$pid"; then
        rm -f "$pidfile"
        return 0
    fi
    if ! is_daemon "$name" "$pid" "$pidfile"; then
        log "pid $pid in $pidfile is not this script's $name ($(readlink "/proc/$pid/exe" 2>/dev/null || echo '?'): $(cmdline_of "$pid")): not killed"
        return 1
    fi
    kill "$pid"
    for ((i = 0; i < 60; i++)); do # 30 s to end, then killed
        alive "$pid" || break
        sleep 0.5
    done
    if alive "$pid"; then kill -9 "$pid"; fi
    log "stopped $name ($pid)"
    rm -f "$pidfile"
}

remove_configs() { # what start wrote, and nothing else
    local f
    for f in "$ETC/slurm.conf" "$ETC/slurmdbd.conf" "$ETC"/slurm.conf.?????? "$ETC"/slurmdbd.conf.??????; do
        [[ -e $f || -L $f ]] || continue
        if is_ours "$f"; then
            rm -f "$f"
            log "removed $f"
        else
            log "$f is not this script's: left"
        fi
    done
}

stop() { # the daemons in the reverse order of their start, each by the pid it wrote
    local refused=0 d
    FOUND=()
    check_state_dir
    if ((${#FOUND[@]})); then
        log "${FOUND[0]}: its pid files and records not read, nothing killed"
        refused=1
    elif [[ -d $DIR ]]; then
        for d in slurmd:run/slurmd.pid slurmctld:run/slurmctld.pid slurmdbd:run/slurmdbd.pid \
            mariadbd:mysql/mariadb.pid munged:munge/munged.pid; do
            stop_daemon "${d%%:*}" "$DIR/${d#*:}" || refused=1
        done
        disable_enabled
        if [[ -f $DIR/made-run-munge ]]; then
            rmdir "$SYSROOT/run/munge" 2>/dev/null || true
            rm -f "$DIR/made-run-munge"
        fi
        rm -f "$DIR/db.pass"
    fi
    remove_configs
    return "$refused"
}

main() {
    case "${1:-}" in
    check)
        checks
        log "checks passed: nothing of another Slurm, munge or MySQL found"
        ;;
    start) start ;;
    stop) stop ;;
    *)
        echo "usage: $0 check|start|stop" >&2
        exit 2
        ;;
    esac
}

# sourced (by the tests), it only defines its functions
if [[ ${BASH_SOURCE[0]} == "$0" ]]; then main "$@"; fi
