#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A one-node Slurm cluster on this machine, for trying driftlab's Slurm path
# (and for its test): munged, slurmctld and slurmd on localhost, everything
# (key, configuration, state, logs, sockets, the daemons' pids) under one
# folder, nothing in /etc touched.
#   bash tools/slurm/local_cluster.sh check       says whether this machine can host it
#   bash tools/slurm/local_cluster.sh start DIR   prints the SLURM_CONF to export
#   bash tools/slurm/local_cluster.sh stop DIR    stops every daemon DIR/pids names
# start checks first what the cluster needs and, when something is missing,
# exits 77 with one line naming it (root, Debian's slurm-wlm and munge, a
# localhost that resolves, a cgroup file system), before starting anything.
# Every step it waits for is bounded; one that does not happen stops what was
# started and exits 1 with the step and the last lines of the daemon's log.
set -euo pipefail

command=${1:-}
dir=${2:-}
usage() {
  echo "usage: bash tools/slurm/local_cluster.sh check | start DIR | stop DIR" >&2
  exit 2
}

# check: the first thing this machine lacks, or nothing.
missing_requirement() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "needs root (slurmd must start jobs as their user)"
    return
  fi
  local tool
  for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo getent timeout setsid; do
    if ! command -v "$tool" >/dev/null; then
      echo "$tool missing (apt-get install slurm-wlm munge)"
      return
    fi
  done
  # slurmd looks its own node name up, and retries for minutes when it cannot.
  if ! timeout 5 getent hosts localhost >/dev/null; then
    echo "the name localhost does not resolve (/etc/hosts needs '127.0.0.1 localhost')"
    return
  fi
  # Slurm 22.05's slurmd initializes its cgroup plugin even with
  # proctrack/linuxproc and task/none, which this cluster uses: it needs a
  # cgroup v2 file system, or a v1 hierarchy with its systemd part.
  if [ ! -f /sys/fs/cgroup/cgroup.controllers ] && [ ! -d /sys/fs/cgroup/systemd ]; then
    echo "no cgroup file system at /sys/fs/cgroup (slurmd cannot start without one)"
    return
  fi
}

# running PID: the process exists and has not exited (a zombie has).
running() {
  [ -r "/proc/$1/status" ] && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status" 2>/dev/null
}

# stop: TERM, then KILL after 5 s, every pid DIR/pids names; fails when one survives.
stop() {
  local pids=() pid
  [ -f "$dir/pids" ] && mapfile -t pids < "$dir/pids"
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do running "$pid" || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  local alive=()
  for pid in "${pids[@]}"; do
    for _ in $(seq 20); do running "$pid" || break; sleep 0.1; done
    if running "$pid"; then alive+=("$pid"); fi
  done
  if [ ${#alive[@]} -gt 0 ]; then
    echo "local_cluster.sh: still running after SIGKILL: ${alive[*]}" >&2
    return 1
  fi
  rm -f "$dir/pids"
}

# fail STEP LOG: the step that did not happen and the log that says why, then stop.
fail() {
  echo "local_cluster.sh: $1; the last lines of $2:" >&2
  tail -n 20 "$2" >&2 2>/dev/null || echo "  (no log)" >&2
  stop || true
  exit 1
}

# wait_for SECONDS COMMAND...: true once COMMAND succeeds, false after SECONDS.
wait_for() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$deadline" ] || return 1
    sleep 0.2
  done
}

case "$command" in
  check)
    reason=$(missing_requirement)
    if [ -n "$reason" ]; then echo "local_cluster.sh: cannot host a cluster: $reason"; exit 77; fi
    echo "local_cluster.sh: this machine can host a one-node cluster"
    exit 0
    ;;
  stop)
    [ -n "$dir" ] || usage
    [ -d "$dir" ] || exit 0
    dir=$(cd "$dir" && pwd)
    stop
    exit
    ;;
  start) [ -n "$dir" ] || usage ;;
  *) usage ;;
esac

reason=$(missing_requirement)
if [ -n "$reason" ]; then
  echo "local_cluster.sh: cannot host a cluster: $reason" >&2
  exit 77
fi
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if [ -s "$dir/pids" ]; then
  echo "local_cluster.sh: $dir already has a cluster (stop it first)" >&2
  exit 2
fi

# Each daemon in the foreground of its own session, its pid kept at once, so
# that stop finds it whatever happens to whoever started it.
daemon() {
  local log=$1
  shift
  setsid "$@" >>"$log" 2>&1 < /dev/null &
  echo $! >> "$dir/pids"
}

mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
[ -f "$dir/munge/munge.key" ] || timeout 10 mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
daemon "$dir/munged.log" munged --foreground --force --key-file="$dir/munge/munge.key" \
  --socket="$dir/munge/munge.socket" --pid-file="$dir/munged.pid" --seed-file="$dir/munge/munged.seed"
wait_for 10 test -S "$dir/munge/munge.socket" || fail "munged did not open its socket within 10 s" "$dir/munged.log"

# Ports away from Slurm's defaults (6817/6818), so as not to meet a real one.
port_base=$((20000 + RANDOM % 20000))
cpus=$(nproc)
memory_mb=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
cat > "$dir/slurm.conf" <<CONF
ClusterName=driftlab-local
SlurmctldHost=localhost
SlurmctldPort=$port_base
SlurmdPort=$((port_base + 1))
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SchedulerType=sched/backfill
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
daemon "$dir/slurmctld.out" slurmctld -D -c -f "$SLURM_CONF"   # -c: a fresh cluster, no saved state
wait_for 20 timeout 5 scontrol ping || fail "slurmctld did not answer within 20 s" "$dir/slurmctld.log"
daemon "$dir/slurmd.out" slurmd -D -f "$SLURM_CONF"
slurmd_pid=$(tail -n 1 "$dir/pids")
node_up() {
  case "$(timeout 5 sinfo -h -N -o '%t' 2>/dev/null)" in idle* | mix* | alloc*) return 0 ;; esac
  return 1
}
node_up_or_slurmd_gone() { node_up || ! running "$slurmd_pid"; }
wait_for 30 node_up_or_slurmd_gone || true
if ! node_up; then
  if grep -q "Unable to initialize cgroup plugin" "$dir/slurmd.log" 2>/dev/null; then
    stop || true
    echo "local_cluster.sh: cannot host a cluster: slurmd could not use this machine's cgroups ($(grep -m1 'error:' "$dir/slurmd.log" | sed 's/^.*error: //'))" >&2
    exit 77
  fi
  running "$slurmd_pid" || fail "slurmd exited before its node took jobs" "$dir/slurmd.log"
  fail "the node did not take jobs within 30 s (state '$(timeout 5 sinfo -h -N -o '%t' 2>/dev/null || echo none)')" "$dir/slurmd.log"
fi
echo "export SLURM_CONF=$SLURM_CONF"
