#!/usr/bin/env bash
# A single-node Slurm cluster on this host, for tests and CI: munged, slurmctld
# and slurmd (Debian 12's munge and slurm-wlm) with their key, config, state,
# logs and sockets under one folder, listening on 127.0.0.1 only.
#
#   bash scripts/slurm_local.sh start    # writes the config, starts the daemons, waits for the node
#   bash scripts/slurm_local.sh status   # exit 0 when the cluster answers
#   bash scripts/slurm_local.sh conf     # prints the slurm.conf path (export SLURM_CONF=...)
#   bash scripts/slurm_local.sh stop     # stops the daemons it started
#
# TB_SLURM_DIR (default /tmp/teachbench-slurm) is the folder; TB_SLURM_PORT
# (default 16817) the controller's port (slurmd takes the next one). Needs root
# (the daemons run as root; jobs run as the submitting user). Exit 3 when it
# cannot run here (not root, packages missing), 1 when a daemon did not come up.
set -euo pipefail

DIR="${TB_SLURM_DIR:-/tmp/teachbench-slurm}"
PORT="${TB_SLURM_PORT:-16817}"
CONF="$DIR/slurm.conf"
NODE=tbnode
export SLURM_CONF="$CONF"

say() { echo "slurm_local: $*" >&2; }

running() {  # the controller answers and the node is up
  [ -f "$CONF" ] || return 1
  command -v sinfo >/dev/null || return 1
  local state
  state=$(timeout 10 sinfo -h -n "$NODE" -o %t 2>/dev/null) || return 1
  case "$state" in idle*|mix*|alloc*|comp*) return 0 ;; *) return 1 ;; esac
}

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop() {
  for p in slurmd slurmctld munged; do
    local pidf="$DIR/run/$p.pid"
    if alive "$pidf"; then
      local pid
      pid=$(cat "$pidf")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$pidf"
  done
}

check() {
  if [ "$(id -u)" -ne 0 ]; then say "needs root to start munged, slurmctld and slurmd"; exit 3; fi
  local missing=()
  for b in munged slurmctld slurmd sbatch sinfo; do
    command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] || missing+=("$b")
  done
  if [ ${#missing[@]} -ne 0 ]; then
    say "missing ${missing[*]}; install slurm-wlm and munge (bash scripts/setup_slurm.sh)"
    exit 3
  fi
}

write_config() {
  mkdir -p "$DIR"/{etc,run,log,state,spool,munge}
  chmod 0755 "$DIR" "$DIR/run" "$DIR/log"
  chmod 0700 "$DIR/etc" "$DIR/state" "$DIR/spool" "$DIR/munge"
  if [ ! -s "$DIR/etc/munge.key" ]; then
    dd if=/dev/urandom of="$DIR/etc/munge.key" bs=1024 count=1 status=none
  fi
  chmod 0400 "$DIR/etc/munge.key"
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
  cat >"$CONF" <<EOF
# teachbench's single-node test cluster (written by scripts/slurm_local.sh)
ClusterName=teachbench
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=300
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$(hostname -s) CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  if running; then say "already running ($CONF)"; echo "$CONF"; return 0; fi
  check
  stop
  write_config
  /usr/sbin/munged --force --socket="$DIR/munge/munge.socket" --key-file="$DIR/etc/munge.key" \
    --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/munged.seed"
  /usr/sbin/slurmctld -f "$CONF" -c
  /usr/sbin/slurmd -f "$CONF" -N "$NODE"
  for _ in $(seq 100); do
    if running; then say "up ($CONF)"; echo "$CONF"; return 0; fi
    sleep 0.2
  done
  say "the node did not come up; logs in $DIR/log:"
  tail -n 5 "$DIR"/log/*.log >&2 || true
  stop
  exit 1
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) running ;;
  conf) echo "$CONF" ;;
  *) echo "usage: $0 start|stop|status|conf" >&2; exit 2 ;;
esac
