#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for pendulard --executor slurm and its tests.
#   deploy/slurm-local.sh start    install if needed (deploy/install-deps.sh --slurm), start munged,
#                                  slurmctld and slurmd, wait for the node to be idle; prints
#                                  SLURM_CONF=... as its last line. Idempotent: a running cluster
#                                  is left as it is.
#   deploy/slurm-local.sh stop     cancel its jobs, stop slurmctld, slurmd and munged (idempotent)
#   deploy/slurm-local.sh status   exit 0 when the node answers idle or busy
# Everything lives in $PENDULAR_SLURM_DIR (default /tmp/pendular-slurm); the config is
# $PENDULAR_SLURM_DIR/slurm.conf, so sbatch and squeue need SLURM_CONF pointing at it.
# No systemd needed: the daemons daemonise themselves. Needs root (munged runs as munge).
# AuthInfo=cred_expire=30 makes a requeued job start again after about 45 s instead of 2 min.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${PENDULAR_SLURM_DIR:-/tmp/pendular-slurm}"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"
cmd="${1:-}"

say() { echo "slurm-local: $*" >&2; }

node_state() { sinfo -h -N -o %T 2>/dev/null | head -1; }

running() {
  [[ -f "$conf" ]] || return 1
  scontrol ping >/dev/null 2>&1 || return 1
  case "$(node_state)" in idle* | mixed* | allocated* | completing*) return 0 ;; esac
  return 1
}

pid_alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

write_conf() {
  local host node_line mem free_mb
  host="$(hostname -s)"
  if ! getent hosts "$host" >/dev/null; then
    say "adding $host to /etc/hosts"
    echo "127.0.0.1 $host" >>/etc/hosts
  fi
  # The node as slurmd sees it, with RealMemory kept below free memory (else the node drains).
  node_line="$(slurmd -C | head -1)"
  free_mb="$(free -m | awk '/^Mem:/ {print $7}')"
  mem=$((free_mb / 2))
  node_line="$(echo "$node_line" | sed -E "s/RealMemory=[0-9]+/RealMemory=$mem/") NodeAddr=127.0.0.1 State=UNKNOWN"
  mkdir -p "$dir/state" "$dir/spool"
  cat >"$conf.new" <<EOF
# Written by deploy/slurm-local.sh: one node, no accounting, no systemd.
ClusterName=pendular-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=cred_expire=30
CommunicationParameters=NoInAddrAny
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=300
KillWait=5
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
$node_line
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.new" "$conf"
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return 0; fi
  [[ -f /etc/munge/munge.key ]] || { mungekey --create 2>/dev/null || /usr/sbin/create-munge-key -f; }
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /run/munge /var/lib/munge /var/log/munge
  chmod 755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  touch "$dir/munged.ours"  # stop ends only a munged this script started
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  say "munged did not start"
  return 1
}

case "$cmd" in
  start)
    if running; then
      say "already running (node $(node_state))"
      echo "SLURM_CONF=$conf"
      exit 0
    fi
    command -v slurmctld >/dev/null && command -v munged >/dev/null || "$root/deploy/install-deps.sh" --slurm >&2
    [[ $(id -u) -eq 0 ]] || { say "needs root to start munged, slurmctld and slurmd"; exit 1; }
    write_conf
    start_munge
    pid_alive "$dir/slurmctld.pid" || slurmctld -i
    for _ in $(seq 100); do scontrol ping >/dev/null 2>&1 && break; sleep 0.1; done
    pid_alive "$dir/slurmd.pid" || slurmd
    for _ in $(seq 300); do
      case "$(node_state)" in
        idle* | mixed* | allocated*) break ;;
        down* | drain*) scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true ;;
      esac
      sleep 0.1
    done
    if ! running; then
      say "the node did not come up: $(node_state); see $dir/slurmctld.log and $dir/slurmd.log"
      exit 1
    fi
    say "running: node $(node_state), config $conf"
    echo "SLURM_CONF=$conf"
    ;;
  stop)
    if [[ -f "$conf" ]] && scontrol ping >/dev/null 2>&1; then
      # Its jobs first (their steps would outlive slurmd), then the daemons.
      ids="$(squeue -h -o %i 2>/dev/null | tr '\n' ' ')"
      if [[ -n "${ids// /}" ]]; then
        # shellcheck disable=SC2086
        scancel $ids >/dev/null 2>&1 || true
        for _ in $(seq 100); do [[ -z "$(squeue -h -t running,completing -o %i 2>/dev/null)" ]] && break; sleep 0.1; done
      fi
      scontrol shutdown >/dev/null 2>&1 || true
    fi
    for p in "$dir/slurmctld.pid" "$dir/slurmd.pid"; do
      for _ in $(seq 50); do pid_alive "$p" || break; sleep 0.1; done
      pid_alive "$p" && kill "$(cat "$p")" 2>/dev/null || true
    done
    if [[ -f "$dir/munged.ours" ]]; then
      if [[ -f /run/munge/munged.pid ]] && pid_alive /run/munge/munged.pid; then
        kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
      fi
      rm -f "$dir/munged.ours"
    fi
    say "stopped"
    ;;
  status)
    if running; then say "running: node $(node_state)"; exit 0; fi
    say "not running"
    exit 1
    ;;
  *)
    echo "usage: deploy/slurm-local.sh start|stop|status" >&2
    exit 2
    ;;
esac
