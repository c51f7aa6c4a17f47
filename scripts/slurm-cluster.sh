#!/usr/bin/env bash
# A throwaway single-node Slurm cluster, private to one directory: its own
# munge key and socket, its own slurm.conf, state, spool, logs and ports, so
# that it disturbs no other munged or Slurm on the machine.
#
#   scripts/slurm-cluster.sh start DIR   start munged, slurmctld and slurmd;
#                                        returns once the node is idle
#   scripts/slurm-cluster.sh stop DIR    stop the daemons started in DIR
#
# Then point the Slurm commands at it: export SLURM_CONF=DIR/slurm.conf.
# Needs root and Debian's slurm-wlm (which brings munge). `start` exits 77,
# saying why, where this machine cannot run a cluster (no root, no Slurm);
# any other failure exits 1 with the daemons' log. The settings are those
# that work without cgroups or accounting (docs/farm.md, "What is tested").
set -euo pipefail

usage() {
    echo "usage: $0 start|stop DIR" >&2
    exit 2
}
[ $# = 2 ] || usage
action=$1
dir=$2

unavailable() {
    echo "$*" >&2
    exit 77
}

# Each daemon's pid file, in the order they are stopped.
pid_files=("$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge-run/munged.pid")

stop() {
    for pid_file in "${pid_files[@]}"; do
        [ -s "$pid_file" ] || continue
        pid=$(cat "$pid_file")
        kill -TERM "$pid" 2>/dev/null || continue
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        kill -KILL "$pid" 2>/dev/null || true
    done
}

# A TCP port on which nothing listens.
free_port() {
    while :; do
        port=$((20000 + RANDOM % 30000))
        (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || {
            echo "$port"
            return
        }
    done
}

fail() {
    echo "$*" >&2
    for log in "$dir"/munge/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log; do
        [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
    done
    stop
    exit 1
}

start() {
    [ "$(id -u)" = 0 ] || unavailable "a Slurm cluster needs root (slurmd runs jobs as their user)"
    for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo runuser; do
        command -v "$tool" >/dev/null || unavailable "$tool is not installed (apt-get install slurm-wlm)"
    done
    id munge >/dev/null 2>&1 || unavailable "no munge user (apt-get install munge)"
    mkdir -p "$dir"/{munge,munge-run,state,spool}
    # munged runs as the munge user. Like Debian's /etc/munge and
    # /run/munge, its key is in a directory only it may read, and its socket
    # in one that every user may enter but only it may write to.
    chmod 0755 "$dir" "$dir/munge-run"
    chmod 0700 "$dir/munge"
    chown munge:munge "$dir/munge" "$dir/munge-run"
    runuser -u munge -- mungekey --create --keyfile="$dir/munge/munge.key"
    runuser -u munge -- munged --socket="$dir/munge-run/munge.socket" \
        --key-file="$dir/munge/munge.key" --pid-file="$dir/munge-run/munged.pid" \
        --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" ||
        fail "munged did not start"

    node=$(hostname -s)
    ctld_port=$(free_port)
    slurmd_port=$(free_port)
    while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
    cat >"$dir/slurm.conf" <<EOF
ClusterName=hilight-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge-run/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
# SIGTERM, then 10 s (default 30) for the frames in flight, then SIGKILL.
KillWait=10
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -i || fail "slurmctld did not start"
    slurmd -N "$node" || fail "slurmd did not start"
    for _ in $(seq 150); do
        state=$(sinfo --noheader --nodes="$node" --format=%t 2>/dev/null || true)
        [ "$state" = idle ] && return
        sleep 0.2
    done
    fail "the node is not idle after 30 s (sinfo says '${state:-nothing}')"
}

case $action in
start) start ;;
stop) stop ;;
*) usage ;;
esac
