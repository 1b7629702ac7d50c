#!/usr/bin/env bash
# A single-node SLURM cluster on this machine, for `make test-slurm` (not part of
# `make test`). Debian packages slurm-wlm and munge, a munge key, a minimal slurm.conf
# (select/cons_tres, proctrack/linuxproc, no accounting daemon, a large MinJobAge so that
# squeue still reports finished jobs), slurmctld and slurmd started without systemd.
#
#   tests/slurm/local-slurm.sh start    install if needed, configure, start, wait for the node
#   tests/slurm/local-slurm.sh stop     stop the daemons this script started (by pid file),
#                                       purge the packages it installed, remove its slurm.conf
#   tests/slurm/local-slurm.sh status   sinfo and scontrol ping
#
# Exit status 77 means "skipped", with the reason on stderr: not root, no apt-get, no
# package source for slurm-wlm/munge, or an /etc/slurm/slurm.conf that this script did not
# write (a real cluster's configuration is never overwritten).
set -euo pipefail

STATE=${GAITFRACTAL_SLURM_STATE:-/var/tmp/gaitfractal-slurm}  # spool, pid files, logs
CONF=/etc/slurm/slurm.conf
MARK="# written by gaitfractal tests/slurm/local-slurm.sh"
PARTITION=${GAITFRACTAL_SLURM_PARTITION:-debug}

skip() { echo "local-slurm: SKIP: $*" >&2; exit 77; }
say() { echo "local-slurm: $*" >&2; }

have_slurm() {
  command -v slurmctld >/dev/null && command -v slurmd >/dev/null &&
    command -v sbatch >/dev/null && command -v squeue >/dev/null && command -v munged >/dev/null
}

install_packages() {
  have_slurm && return 0
  command -v apt-get >/dev/null || skip "slurm-wlm is not installed and there is no apt-get to install it"
  say "installing slurm-wlm and munge with apt-get (log: $STATE/apt.log)"
  export DEBIAN_FRONTEND=noninteractive
  dpkg-query -W -f='${Package}\n' | sort >"$STATE/packages.before"
  if ! apt-get install -y -q slurm-wlm munge >"$STATE/apt.log" 2>&1; then
    apt-get update -q >>"$STATE/apt.log" 2>&1 || true
    apt-get install -y -q slurm-wlm munge >>"$STATE/apt.log" 2>&1 ||
      skip "apt-get could not install slurm-wlm and munge (no package source?); see $STATE/apt.log"
  fi
  # what this script installed (slurm-wlm, munge and their dependencies), for stop
  dpkg-query -W -f='${Package}\n' | sort | comm -13 "$STATE/packages.before" - \
    >"$STATE/packages.installed"
  say "installed $(wc -l <"$STATE/packages.installed") packages (purged again by stop)"
  have_slurm || skip "slurm-wlm installed but slurmctld/slurmd/sbatch/munged not found"
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    say "munged already running"
    return 0
  fi
  mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
  if [ ! -s /etc/munge/munge.key ]; then
    if command -v mungekey >/dev/null; then
      mungekey --create --keyfile=/etc/munge/munge.key
    else
      dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
  fi
  chown munge:munge /etc/munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge
  chmod 0400 /etc/munge/munge.key
  chmod 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  touch "$STATE/munged.started"
  for _ in $(seq 20); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  echo "local-slurm: munged did not come up" >&2
  exit 1
}

write_conf() {
  if [ -e "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    skip "$CONF exists and was not written by this script: not touching a real configuration"
  fi
  local host cpus mem_mb
  host=$(hostname -s)
  cpus=$(nproc)
  # the machine's memory in MB, less 512 MB for the system (a cgroup limit if lower)
  mem_mb=$(awk '/^MemTotal:/ {print int($2 / 1024) - 512}' /proc/meminfo)
  if [ -r /sys/fs/cgroup/memory.max ] && [ "$(cat /sys/fs/cgroup/memory.max)" != max ]; then
    local cg=$(( $(cat /sys/fs/cgroup/memory.max) / 1048576 - 512 ))
    [ "$cg" -lt "$mem_mb" ] && mem_mb=$cg
  fi
  mkdir -p /etc/slurm "$STATE/slurmctld" "$STATE/slurmd"
  cat >"$CONF" <<EOF
$MARK
# A single-node test cluster: $cpus CPUs, $mem_mb MB, partition $PARTITION.
ClusterName=gaitfractal
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/slurmctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
SchedulerType=sched/backfill
MpiDefault=none
# no accounting daemon: sacct has nothing to ask, so jobs are followed with squeue
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# keep finished jobs in slurmctld (and so in squeue / scontrol) for a day
MinJobAge=86400
ReturnToService=2
SlurmdTimeout=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  say "wrote $CONF ($cpus CPUs, $mem_mb MB)"
}

running() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

wait_for_node() {
  local host state
  host=$(hostname -s)
  for _ in $(seq 60); do
    state=$(sinfo -h -N -n "$host" -o %T 2>/dev/null || true)
    case "$state" in
      idle* | mixed* | allocated*) say "node $host is $state"; return 0 ;;
      down* | drain*) scontrol update NodeName="$host" State=RESUME 2>/dev/null || true ;;
    esac
    sleep 1
  done
  echo "local-slurm: node $host did not become idle (state: ${state:-none}); see $STATE/*.log" >&2
  exit 1
}

start() {
  [ "$(id -u)" -eq 0 ] || skip "needs root (installs packages, writes $CONF, runs the daemons)"
  mkdir -p "$STATE"
  install_packages
  write_conf
  start_munge
  if running "$STATE/slurmctld.pid"; then
    say "slurmctld already running"
  else
    slurmctld
    touch "$STATE/slurmctld.started"
  fi
  for _ in $(seq 30); do scontrol ping >/dev/null 2>&1 && break; sleep 1; done
  if running "$STATE/slurmd.pid"; then
    say "slurmd already running"
  else
    slurmd
    touch "$STATE/slurmd.started"
  fi
  wait_for_node
}

stop_one() {  # stop a daemon by its pid file, if this script started it
  local name=$1 pidfile=$2
  if [ -e "$STATE/$name.started" ] && running "$pidfile"; then
    kill "$(cat "$pidfile")"
    say "stopped $name"
  fi
  rm -f "$STATE/$name.started"
}

stop() {
  stop_one slurmd "$STATE/slurmd.pid"
  stop_one slurmctld "$STATE/slurmctld.pid"
  stop_one munged /run/munge/munged.pid
  # leave the machine as start found it: its slurm.conf and the packages it installed go
  if [ -e "$CONF" ] && grep -qF "$MARK" "$CONF"; then
    rm -f "$CONF"
    say "removed $CONF"
  fi
  if [ -s "$STATE/packages.installed" ]; then
    say "purging the $(wc -l <"$STATE/packages.installed") packages start installed"
    DEBIAN_FRONTEND=noninteractive xargs apt-get purge -y -q \
      <"$STATE/packages.installed" >>"$STATE/apt.log" 2>&1 ||
      { echo "local-slurm: apt-get purge failed; see $STATE/apt.log" >&2; return 1; }
    rm -f "$STATE/packages.installed"
  fi
}

case "${1:-start}" in
  start) start ;;
  stop) stop ;;
  status) sinfo; scontrol ping ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
