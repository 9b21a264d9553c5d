#!/usr/bin/env bash
# A real single-node Slurm on localhost, for the opt-in Slurm test (SYLVA_SLURM_TEST=1) and for
# trying `sylva sweep --slurm` on one machine:
#   bash scripts/slurm_local.sh start   # installs slurm-wlm and munge if needed, starts munged,
#                                       # slurmctld and slurmd; prints the SLURM_CONF to export
#   bash scripts/slurm_local.sh stop
# The configuration lives in /tmp/sylva-slurm (SLURM_CONF points there); /etc is not touched
# except for munge's key. Needs root.
set -euo pipefail
DIR=/tmp/sylva-slurm
CONF=$DIR/slurm.conf
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo

stop() {
  for p in slurmd slurmctld; do pkill -x "$p" 2>/dev/null || true; done
  if [ -f $DIR/munged.pid ]; then kill "$(cat $DIR/munged.pid)" 2>/dev/null || true; rm -f $DIR/munged.pid; fi
}

case "${1:-}" in
  start)
    SYLVA_SLURM=1 bash "$(dirname "$0")/setup.sh" >/dev/null
    stop
    mkdir -p $DIR/spool/ctld $DIR/spool/d $DIR/log
    CPUS=$(nproc)
    MEM=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
    cat > $CONF <<CONFEOF
ClusterName=sylva
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$DIR/spool/ctld
SlurmdSpoolDir=$DIR/spool/d
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
NodeName=localhost CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONFEOF
    # munge: a key, its run and state folders, the daemon.
    if [ ! -s /etc/munge/munge.key ]; then
      $SUDO mkdir -p /etc/munge
      $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    $SUDO mkdir -p /run/munge /var/lib/munge /var/log/munge
    $SUDO chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
    $SUDO chmod 0700 /etc/munge && $SUDO chmod 0400 /etc/munge/munge.key
    if id munge >/dev/null 2>&1; then
      $SUDO -u munge munged --force --pid-file=/run/munge/munged.pid 2>/dev/null || $SUDO munged --force
    else
      $SUDO munged --force
    fi
    cp /run/munge/munged.pid $DIR/munged.pid 2>/dev/null || pgrep -x munged > $DIR/munged.pid
    SLURM_CONF=$CONF $SUDO slurmctld -f $CONF
    SLURM_CONF=$CONF $SUDO slurmd -f $CONF -N localhost
    for _ in $(seq 1 50); do
      if SLURM_CONF=$CONF sinfo -h -o %T 2>/dev/null | grep -q idle; then
        echo "export SLURM_CONF=$CONF"
        exit 0
      fi
      sleep 0.2
    done
    echo "slurm_local: the node did not come up; see $DIR/log" >&2
    exit 1
    ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
