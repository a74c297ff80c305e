#!/usr/bin/env bash
# A single-node SLURM 22.05 with accounting, on 127.0.0.1 only, for `make test-slurm`.
#
#   tools/slurm/cluster.sh install   Debian's slurm-wlm, slurmdbd, munge and mariadb-server (as root)
#   tools/slurm/cluster.sh start     munged, mariadbd, slurmdbd, slurmctld and slurmd, all private to
#                                    $HYDROMOUNT_SLURM_DIR (default /tmp/hydromount-slurm)
#   tools/slurm/cluster.sh env       the variables a client needs (eval "$(cluster.sh env)")
#   tools/slurm/cluster.sh stop      stop every daemon `start` started and remove the directory
#
# Every daemon keeps its configuration, state, pid and log in the one directory, so `stop` leaves
# nothing behind, and nothing of the machine's own (/etc/slurm, /etc/munge, /var/lib/mysql) is
# touched. Two paths are shared with the machine, because SLURM's clients and job steps look there
# whatever the environment says: munged's default socket (/run/munge), and /etc/slurm/slurm.conf,
# a link to our configuration that `stop` removes (`start` refuses to run if the machine has a
# slurm.conf of its own). Each wait is bounded; `start` stops what it started if any step fails.
set -euo pipefail

DIR="${HYDROMOUNT_SLURM_DIR:-/tmp/hydromount-slurm}"
CLUSTER=hydromount
ACCOUNT=hydromount
PARTITION=local
NODE=localhost
# Ports on 127.0.0.1; override if the machine already uses them.
CTLD_PORT="${HYDROMOUNT_SLURMCTLD_PORT:-6817}"
SLURMD_PORT="${HYDROMOUNT_SLURMD_PORT:-6818}"
DBD_PORT="${HYDROMOUNT_SLURMDBD_PORT:-6819}"
DB_PORT="${HYDROMOUNT_MARIADB_PORT:-3307}"
START_TIMEOUT_S=60

say() { echo "[slurm] $*" >&2; }

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...: poll COMMAND until it succeeds
    local limit=$1 what=$2
    shift 2
    local deadline=$((SECONDS + limit))
    until "$@" >/dev/null 2>&1; do
        if ((SECONDS >= deadline)); then
            say "timed out after ${limit} s waiting for ${what}"
            return 1
        fi
        sleep 0.5
    done
}

install() {
    if command -v slurmctld >/dev/null && command -v slurmdbd >/dev/null && command -v munged >/dev/null &&
        command -v mariadbd >/dev/null; then
        say "slurm-wlm, slurmdbd, munge and mariadb-server are installed"
        return
    fi
    if [[ $(id -u) -ne 0 ]]; then
        say "installing the SLURM packages needs root (apt-get); run as root or install them by hand:"
        say "  apt-get install slurm-wlm slurmdbd munge mariadb-server"
        exit 1
    fi
    say "installing slurm-wlm, slurmdbd, munge and mariadb-server (apt-get)"
    # policy-rc.d keeps the packages from starting their own system daemons: ours are private.
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
    chmod +x /usr/sbin/policy-rc.d
    timeout 600 apt-get update -qq
    DEBIAN_FRONTEND=noninteractive timeout 900 apt-get install -y -qq --no-install-recommends \
        slurm-wlm slurmdbd munge mariadb-server mariadb-client >/dev/null
}

client_env() {
    echo "export SLURM_CONF=$DIR/etc/slurm.conf"
}

write_config() {
    local memory_mb cpus
    cpus=$(nproc)
    # RealMemory must not exceed what slurmd finds, or the node is drained.
    memory_mb=$(($(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 512))
    mkdir -p "$DIR"/{etc,state,spool,log,run,mysql}
    # munged wants its socket's directories searchable by all; the database password file is 600.
    chmod 755 "$DIR" "$DIR/run"
    cat >"$DIR/etc/slurm.conf" <<EOF
ClusterName=$CLUSTER
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$DBD_PORT
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$NODE CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
    cat >"$DIR/etc/slurmdbd.conf" <<EOF
AuthType=auth/munge
DbdHost=$NODE
DbdAddr=127.0.0.1
DbdPort=$DBD_PORT
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=hydromount-local
StorageLoc=slurm_acct_db
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
EOF
    chmod 600 "$DIR/etc/slurmdbd.conf"
}

start_munge() {
    # SLURM's clients reach munged on its default socket whatever AuthInfo says, so ours listens
    # there, with a private key. A munged the machine already runs is used as it is, and left alone.
    if munge --string=ping >/dev/null 2>&1; then
        say "using the machine's running munged"
        return
    fi
    mkdir -p /run/munge
    dd if=/dev/urandom of="$DIR/etc/munge.key" bs=1024 count=1 status=none
    chmod 400 "$DIR/etc/munge.key"
    /usr/sbin/munged --force --key-file="$DIR/etc/munge.key" \
        --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/run/munge.seed"
    wait_for 20 munged munge --string=ping
}

start_mariadb() {
    mariadb-install-db --user=root --datadir="$DIR/mysql" --auth-root-authentication-method=normal \
        --skip-test-db >"$DIR/log/mariadb-install.log" 2>&1
    # nohup + setsid: mariadbd must outlive this script; --bind-address keeps it on loopback.
    setsid nohup /usr/sbin/mariadbd --no-defaults --user=root --datadir="$DIR/mysql" \
        --socket="$DIR/run/mysql.sock" --port="$DB_PORT" --bind-address=127.0.0.1 \
        --pid-file="$DIR/run/mariadb.pid" --log-error="$DIR/log/mariadb.log" \
        --innodb-buffer-pool-size=64M --skip-name-resolve >/dev/null 2>&1 </dev/null &
    wait_for "$START_TIMEOUT_S" mariadbd mariadb --no-defaults -S "$DIR/run/mysql.sock" -u root -e 'select 1'
    mariadb --no-defaults -S "$DIR/run/mysql.sock" -u root <<'EOF'
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY 'hydromount-local';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
FLUSH PRIVILEGES;
EOF
}

start() {
    if [[ -e "$DIR" ]]; then
        say "$DIR exists: a cluster is running or was not stopped; run '$0 stop' first"
        exit 1
    fi
    install
    if [[ -e /etc/slurm/slurm.conf || -L /etc/slurm/slurm.conf ]]; then
        say "/etc/slurm/slurm.conf exists: this machine has a SLURM of its own; not starting a test one"
        exit 1
    fi
    trap 'say "start failed; logs in $DIR/log:"; tail -n 20 "$DIR"/log/*.log >&2 || true; stop; exit 1' ERR
    write_config
    export SLURM_CONF="$DIR/etc/slurm.conf"
    mkdir -p /etc/slurm
    ln -s "$DIR/etc/slurm.conf" /etc/slurm/slurm.conf
    start_munge
    say "munged up"
    start_mariadb
    say "mariadbd up on 127.0.0.1:$DB_PORT"
    /usr/sbin/slurmdbd
    wait_for "$START_TIMEOUT_S" slurmdbd timeout 5 sacctmgr -n list cluster
    sacctmgr -i add cluster "$CLUSTER" >/dev/null
    sacctmgr -i add account "$ACCOUNT" cluster="$CLUSTER" description=hydromount organization=hydromount >/dev/null
    sacctmgr -i add user "$(id -un)" account="$ACCOUNT" cluster="$CLUSTER" >/dev/null
    say "slurmdbd up on 127.0.0.1:$DBD_PORT (cluster $CLUSTER, account $ACCOUNT)"
    /usr/sbin/slurmctld
    wait_for "$START_TIMEOUT_S" slurmctld timeout 5 scontrol ping
    /usr/sbin/slurmd -N "$NODE"
    wait_for "$START_TIMEOUT_S" "node $NODE idle" bash -c "timeout 5 sinfo -h -N -o '%t' | grep -qx idle"
    trap - ERR
    say "slurmctld and slurmd up; partition $PARTITION, node $NODE idle"
}

stop_pidfile() {  # stop_pidfile NAME: TERM, wait up to 15 s, then KILL
    local file="$DIR/run/$1.pid" pid
    [[ -f "$file" ]] || return 0
    pid=$(cat "$file" 2>/dev/null || true)
    [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null || return 0
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 30); do
        kill -0 "$pid" 2>/dev/null || return 0
        sleep 0.5
    done
    say "$1 (pid $pid) did not stop in 15 s; killing it"
    kill -KILL "$pid" 2>/dev/null || true
}

stop() {
    trap - ERR
    set +e
    [[ -d "$DIR" ]] || return 0
    export SLURM_CONF="$DIR/etc/slurm.conf"
    if [[ -f "$DIR/run/slurmctld.pid" ]]; then
        timeout 20 scancel --full --quiet --user="$(id -un)" 2>/dev/null
    fi
    for daemon in slurmd slurmctld slurmdbd mariadb munged; do
        stop_pidfile "$daemon"
    done
    # Anything still running from the directory (a job step, a stray daemon) goes too.
    pkill -KILL -f -- "$DIR" 2>/dev/null
    # Our link only: a real file there is the machine's own.
    if [[ -L /etc/slurm/slurm.conf && $(readlink /etc/slurm/slurm.conf) == "$DIR/etc/slurm.conf" ]]; then
        rm -f /etc/slurm/slurm.conf
    fi
    rm -rf "$DIR"
    say "stopped; $DIR removed"
}

case "${1:-}" in
install) install ;;
start) start ;;
stop) stop ;;
env) client_env ;;
*)
    echo "usage: $0 install|start|stop|env" >&2
    exit 2
    ;;
esac
