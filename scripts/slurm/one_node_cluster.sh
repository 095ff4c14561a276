#!/usr/bin/env bash
# one_node_cluster.sh: a throw-away one-node Slurm cluster (munged + slurmctld + slurmd) whose
# files all live in one folder: to try the sweep scripts on one machine, and for the test
# tests/slurm_one_node.sh. No systemd, nothing in /etc/munge, /etc/slurm, /run or /var/spool.
#
#   one_node_cluster.sh start DIR   start munged, slurmctld, slurmd; wait for the node to be idle
#   one_node_cluster.sh stop DIR    cancel the jobs, stop every daemon by pid, check none is left
#   one_node_cluster.sh env DIR     print "export SLURM_CONF=..." for the client commands
#
# Needs root (SlurmUser=root) and Debian's slurmctld, slurmd, slurm-client and munge
# (scripts/setup.sh installs them). Environment (optional):
#   SLURM_PROTO_CTLD_PORT (6817), SLURM_PROTO_SLURMD_PORT (6818), SLURM_PROTO_WAIT (60 s for
#   the node), SLURM_PROTO_CPUS, SLURM_PROTO_REALMEM (MiB), SLURM_PROTO_RTS (ReturnToService),
#   SLURM_PROTO_MINJOBAGE, SLURM_PROTO_EXTRA_CONF (extra slurm.conf lines).
# Pitfalls it handles: munged wants every folder above its socket o+x; client commands need
# SLURM_CONF even for -V; a RealMemory or CPU count above the hardware's drains the node;
# slurmstepd keeps no trace of DIR in its command line (found by its environment instead).

set -euo pipefail

PROG=$(basename "$0")
CTLD_PORT=${SLURM_PROTO_CTLD_PORT:-6817}
SLURMD_PORT=${SLURM_PROTO_SLURMD_PORT:-6818}
NODE_WAIT=${SLURM_PROTO_WAIT:-60}
PARTITION="test"

log()  { printf '[%s %s] %s\n' "$PROG" "$(date +%T)" "$*" >&2; }
die()  { log "ERROR: $*"; exit 1; }

need_cmds() {
    local c missing=()
    for c in munged munge unmunge slurmctld slurmd sinfo sbatch squeue scontrol scancel; do
        command -v "$c" >/dev/null 2>&1 || missing+=("$c")
    done
    ((${#missing[@]} == 0)) || die "missing commands: ${missing[*]} (apt-get install -y slurm-wlm munge)"
    [[ $(id -u) == 0 ]] || die "must run as root (SlurmUser=root, SlurmdUser=root)"
}

port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

absdir() { mkdir -p "$1" && (cd "$1" && pwd -P); }

# ---- process helpers (everything by pid) -----------------------------------
alive() {   # alive PID -> 0 if running and not a zombie
    local pid=$1 st
    [[ -n $pid && -r /proc/$pid/stat ]] || return 1
    st=$(sed -E 's/^[0-9]+ \(.*\) ([A-Za-z]).*/\1/' "/proc/$pid/stat" 2>/dev/null) || return 1
    [[ $st != Z && $st != X ]]
}

stop_pid() {  # stop_pid NAME PIDFILE : TERM, wait up to 15 s, then KILL
    local name=$1 pidfile=$2 pid i
    [[ -s $pidfile ]] || return 0
    pid=$(<"$pidfile")
    if alive "$pid"; then
        log "stopping $name (pid $pid)"
        kill -TERM "$pid" 2>/dev/null || true
        for ((i = 0; i < 150; i++)); do alive "$pid" || break; sleep 0.1; done
        if alive "$pid"; then
            log "$name (pid $pid) ignored SIGTERM, sending SIGKILL"
            kill -KILL "$pid" 2>/dev/null || true
            for ((i = 0; i < 50; i++)); do alive "$pid" || break; sleep 0.1; done
        fi
        alive "$pid" && { log "could not stop $name pid $pid"; return 1; }
    fi
    rm -f "$pidfile"
}

# Processes that belong to this cluster:
#  * their command line mentions DIR/ (the daemons: -f DIR/etc/slurm.conf,
#    --socket=DIR/...; batch scripts: DIR/spool/.../slurm_script), or
#  * their environment has SLURM_CONF=DIR/etc/slurm.conf AND they are a
#    slurmstepd or a job process (SLURM_JOB_ID set).  The caller's own shell may
#    have SLURM_CONF exported too, so SLURM_CONF alone is not enough.
# Our own process and its ancestors are never reported; the grep that scans
# /proc matches itself but has exited by the time `alive` checks it.
cluster_pids() {
    local dir=$1 f p anc
    anc=" $(ancestors) "
    {
        grep -lsF -- "$dir/" /proc/[0-9]*/cmdline || true
        for f in $(grep -lsxzF -- "SLURM_CONF=$dir/etc/slurm.conf" /proc/[0-9]*/environ || true); do
            p=${f#/proc/}; p=${p%/environ}
            if [[ $(cat "/proc/$p/comm" 2>/dev/null) == slurmstepd ]] ||
               grep -qsz '^SLURM_JOB_ID=' "$f"; then
                echo "$f"
            fi
        done
    } | sed -E 's#^/proc/([0-9]+)/.*#\1#' | sort -un | while read -r p; do
        [[ $p == "$$" || $p == "$BASHPID" || $anc == *" $p "* ]] && continue
        if alive "$p"; then echo "$p"; fi
    done
}
ancestors() {
    local p=$$ out=""
    while [[ -n $p && $p != 0 ]]; do
        out+="$p "
        p=$(awk '/^PPid:/{print $2}' "/proc/$p/status" 2>/dev/null) || break
    done
    echo "$out"
}

# ---- config ----------------------------------------------------------------
write_conf() {
    local dir=$1 host cpus mem_kb mem_mb
    host=$(hostname -s)
    cpus=${SLURM_PROTO_CPUS:-$(nproc)}
    mem_kb=$(awk '/^MemTotal:/{print $2}' /proc/meminfo)
    # slurmd reports MemTotal/1024 (MiB); configuring MORE than that puts the
    # node into INVAL/DRAIN ("Low RealMemory"), so stay a little below it.
    mem_mb=${SLURM_PROTO_REALMEM:-$(( mem_kb / 1024 * 95 / 100 ))}
    mkdir -p "$dir/etc" "$dir/state" "$dir/spool" "$dir/log" "$dir/run" "$dir/jobs"
    : >"$dir/etc/plugstack.conf"        # keep /etc/slurm/plugstack.conf out of it
    # No cgroup is used (proctrack/linuxproc, task/none), but Slurm 22.05's slurmd loads a
    # cgroup plugin at start-up all the same, and its "autodetect" fails where no cgroup
    # filesystem is mounted (a container, a chroot). Naming the v1 plugin skips the detection;
    # nothing then touches /sys/fs/cgroup.
    printf '%s\n' "# generated by $PROG" "CgroupPlugin=cgroup/v1" "CgroupAutomount=no" \
        >"$dir/etc/cgroup.conf"
    cat >"$dir/etc/slurm.conf" <<EOF
# generated by $PROG for a throw-away one-node test cluster
ClusterName=proto
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid.own
SlurmdPidFile=$dir/run/slurmd.pid.own
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$dir/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=${SLURM_PROTO_RTS:-2}
MailProg=/bin/true
TmpFS=$dir/jobs
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=${SLURM_PROTO_MINJOBAGE:-300}
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP
${SLURM_PROTO_EXTRA_CONF:-}
EOF
}

# ---- start -----------------------------------------------------------------
bg_daemon() {  # bg_daemon NAME PIDFILE LOGFILE CMD... : start CMD in background
    local name=$1 pidfile=$2 logf=$3; shift 3
    # the subshell cd's into DIR (so no daemon or slurmstepd keeps the caller's
    # cwd busy) and exec's setsid, which exec's the daemon: $! is the daemon.
    ( cd "$DAEMON_CWD" && exec setsid "$@" </dev/null >>"$logf" 2>&1 ) &
    local pid=$!
    echo "$pid" >"$pidfile"
    sleep 0.2
    alive "$pid" || { tail -n 20 "$logf" >&2; die "$name exited at once (see $logf)"; }
    log "started $name (pid $pid)"
}

wait_for() {  # wait_for SECONDS DESCRIPTION CMD... : poll CMD every 0.5 s
    local secs=$1 what=$2; shift 2
    local end=$((SECONDS + secs))
    until "$@" >/dev/null 2>&1; do
        ((SECONDS < end)) || { log "timed out after ${secs}s waiting for $what"; return 1; }
        sleep 0.5
    done
}

munge_ok()  { munge -S "$1/munge/munge.socket" -n | unmunge -S "$1/munge/munge.socket"; }
ctld_up()   { SLURM_CONF=$1/etc/slurm.conf scontrol ping | grep -q 'is UP'; }
node_state(){ SLURM_CONF=$1/etc/slurm.conf sinfo -h -N -n "$(hostname -s)" -o %T 2>/dev/null | head -n1; }
node_idle() { [[ $(node_state "$1") == idle ]]; }

cmd_start() {
    local dir
    [[ $# -ge 1 ]] || die "usage: $PROG start DIR"
    need_cmds
    dir=$(absdir "$1")
    for f in munged slurmctld slurmd; do
        if [[ -s $dir/run/$f.pid ]] && alive "$(<"$dir/run/$f.pid")"; then
            die "$f already running for $dir (pid $(<"$dir/run/$f.pid")); stop it first"
        fi
    done
    # a unix socket path must fit in sun_path (108 bytes)
    (( ${#dir} + 20 < 108 )) || die "DIR path too long for a unix socket: $dir"
    [[ $dir != *[[:space:]]* ]] || die "DIR must not contain white space: $dir"
    local port
    for port in "$CTLD_PORT" "$SLURMD_PORT"; do
        ! port_busy "$port" || die "port $port on 127.0.0.1 is in use (set SLURM_PROTO_CTLD_PORT/SLURM_PROTO_SLURMD_PORT)"
    done
    # munged insists that every directory above its socket is o+x
    chmod 755 "$dir"
    mkdir -p "$dir/munge" "$dir/run" "$dir/log"
    chmod 755 "$dir/munge"
    DAEMON_CWD=$dir

    # -- munge: own key, socket, pid, log and seed file inside DIR
    if [[ ! -s $dir/munge/munge.key ]]; then
        if command -v mungekey >/dev/null 2>&1; then
            mungekey --create --keyfile="$dir/munge/munge.key" --bits=1024 >/dev/null 2>&1
        else
            dd if=/dev/urandom of="$dir/munge/munge.key" bs=1 count=1024 status=none
        fi
        chmod 600 "$dir/munge/munge.key"
    fi
    bg_daemon munged "$dir/run/munged.pid" "$dir/log/munged.stdout" \
        munged --foreground --force \
            --key-file="$dir/munge/munge.key" \
            --socket="$dir/munge/munge.socket" \
            --pid-file="$dir/munge/munged.pid" \
            --log-file="$dir/log/munged.log" \
            --seed-file="$dir/munge/munged.seed"
    wait_for 15 "munged socket" munge_ok "$dir" || { cat "$dir/log/munged.log" >&2; cmd_stop "$dir"; exit 1; }

    # -- slurm
    write_conf "$dir"
    export SLURM_CONF=$dir/etc/slurm.conf
    bg_daemon slurmctld "$dir/run/slurmctld.pid" "$dir/log/slurmctld.stdout" \
        slurmctld -D -c -i -f "$dir/etc/slurm.conf"
    wait_for 30 "slurmctld to answer ping" ctld_up "$dir" ||
        { tail -n 30 "$dir/log/slurmctld.log" >&2; cmd_stop "$dir"; exit 1; }
    bg_daemon slurmd "$dir/run/slurmd.pid" "$dir/log/slurmd.stdout" \
        slurmd -D -N "$(hostname -s)" -f "$dir/etc/slurm.conf"

    # -- wait for the node to become idle (bounded)
    local end=$((SECONDS + NODE_WAIT)) st resumed=0
    while :; do
        st=$(node_state "$dir")
        [[ $st == idle ]] && break
        alive "$(<"$dir/run/slurmd.pid")" || { tail -n 30 "$dir/log/slurmd.log" >&2; cmd_stop "$dir"; die "slurmd died"; }
        # ReturnToService=2 should make this unnecessary; keep a one-shot fallback
        if [[ $st == down* || $st == drain* || $st == inval* ]] && ((resumed == 0)); then
            log "node is '$st': $(scontrol show node "$(hostname -s)" | grep -o 'Reason=.*' || true); resuming"
            scontrol update nodename="$(hostname -s)" state=resume || true
            resumed=1
        fi
        if ((SECONDS >= end)); then
            log "node never became idle (state '$st')"
            scontrol show node "$(hostname -s)" >&2 || true
            tail -n 30 "$dir/log/slurmd.log" "$dir/log/slurmctld.log" >&2 || true
            cmd_stop "$dir"; exit 1
        fi
        sleep 0.5
    done
    echo "export SLURM_CONF=$dir/etc/slurm.conf" >"$dir/env.sh"
    log "cluster up in $dir: node $(hostname -s) idle, partition '$PARTITION' (source $dir/env.sh)"
}

# ---- stop ------------------------------------------------------------------
cmd_stop() {
    local dir rc=0 left i
    [[ $# -ge 1 ]] || die "usage: $PROG stop DIR"
    [[ -d $1 ]] || { log "no such directory $1"; return 0; }
    dir=$(cd "$1" && pwd -P)
    export SLURM_CONF=$dir/etc/slurm.conf
    # cancel jobs first so that slurmd reaps its slurmstepd processes
    if [[ -s $dir/run/slurmctld.pid ]] && alive "$(<"$dir/run/slurmctld.pid")" &&
       timeout 10 scontrol ping >/dev/null 2>&1; then
        local jobs
        jobs=$(timeout 10 squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
        if [[ -n ${jobs// /} ]]; then
            log "cancelling jobs: $jobs"
            # shellcheck disable=SC2086
            timeout 10 scancel $jobs 2>/dev/null || true
            for ((i = 0; i < 60; i++)); do
                [[ -z $(timeout 5 squeue -h -o %A 2>/dev/null) ]] && break
                sleep 0.5
            done
        fi
    fi
    stop_pid slurmd    "$dir/run/slurmd.pid"    || rc=1
    stop_pid slurmctld "$dir/run/slurmctld.pid" || rc=1
    stop_pid munged    "$dir/run/munged.pid"    || rc=1
    # anything else still tied to DIR (orphaned slurmstepd, job processes)
    left=$(cluster_pids "$dir" | tr '\n' ' ')
    if [[ -n ${left// /} ]]; then
        log "killing leftover processes: $left"
        # shellcheck disable=SC2086
        kill -KILL $left 2>/dev/null || true
        sleep 0.5
        left=$(cluster_pids "$dir" | tr '\n' ' ')
        [[ -z ${left// /} ]] || { log "still running: $left"; rc=1; }
    fi
    rm -f "$dir/munge/munge.socket" "$dir/munge/munge.socket.lock" "$dir/env.sh"
    ((rc == 0)) && log "cluster in $dir stopped, no processes left"
    return $rc
}

case ${1:-} in
    start)    shift; cmd_start "$@" ;;
    stop)     shift; cmd_stop "$@" ;;
    env)      shift; echo "export SLURM_CONF=$(cd "$1" && pwd -P)/etc/slurm.conf" ;;
    *) echo "usage: $PROG {start DIR|stop DIR|env DIR}" >&2; exit 2 ;;
esac
