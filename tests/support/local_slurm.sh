# A throw-away Slurm cluster on this machine, for tests and benchmarks (source this file):
# munged, slurmctld and slurmd on localhost, one node "ffnode" with 2 CPUs in partition "ff",
# every file (munge key, slurm.conf, state, spool, logs, sockets, pid files) under one folder.
#
#   source tests/support/local_slurm.sh
#   local_slurm_start DIR || { echo "SKIP: $LOCAL_SLURM_WHY"; exit 77; }   # exports SLURM_CONF
#   sbatch ...; local_slurm_wait_idle 60
#   local_slurm_stop                                                        # in an EXIT trap
#
# DIR and every folder above it must be searchable by all users (munged refuses a socket below a
# folder that is not: `chmod 755` a mktemp -d folder).
# local_slurm_start returns 1 with LOCAL_SLURM_WHY set (one line) where the cluster cannot run:
# not root (slurmd runs jobs as their user), a program missing (the Debian packages munge,
# slurmctld, slurmd, slurm-client), no munge key can be made, or a daemon ends or does not come up
# within 20 s (the line then quotes its log's last error); whatever it started is stopped again. The ports are picked
# at random among free ones in 20000-59999. local_slurm_stop ends only the daemons this shell
# started (by their pids) and waits for them; it leaves DIR for the caller to remove.

LOCAL_SLURM_PIDS=()
LOCAL_SLURM_WHY=""

_local_slurm_free_port() {  # a TCP port nothing listens on
  local p k
  for k in $(seq 1 50); do
    p=$((20000 + RANDOM % 40000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then echo "$p"; return 0; fi
  done
  return 1
}

_local_slurm_conf() {  # DIR CTLD_PORT SLURMD_PORT: writes DIR/slurm.conf
  local d=$1
  cat > "$d/slurm.conf" <<EOF
ClusterName=fftest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$2
SlurmdPort=$3
AuthType=auth/munge
AuthInfo=socket=$d/run/munge.sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
MinJobAge=600
NodeName=ffnode NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=ff Nodes=ffnode Default=YES MaxTime=INFINITE State=UP
EOF
}

# Waits up to $1 seconds for `$2...` to succeed; returns 1 on time-out or as soon as one of the
# daemons started so far has ended.
_local_slurm_until() {
  local limit=$1 k pid
  shift
  for k in $(seq 1 $((limit * 5))); do
    "$@" > /dev/null 2>&1 && return 0
    for pid in "${LOCAL_SLURM_PIDS[@]}"; do kill -0 "$pid" 2> /dev/null || return 1; done
    sleep 0.2
  done
  return 1
}

_local_slurm_fail() {  # WHY [LOG]: records why, quoting the log's last error line, and stops what runs
  LOCAL_SLURM_WHY=$1
  if [ -n "${2:-}" ] && [ -s "$2" ]; then
    LOCAL_SLURM_WHY="$1 ($(grep -i -E 'error|fatal' "$2" | tail -1 | tr -d '\r' | cut -c1-200))"
  fi
  local_slurm_stop
  return 1
}

local_slurm_start() {  # DIR
  local d
  d=$(cd "$1" && pwd) || { LOCAL_SLURM_WHY="no folder $1"; return 1; }
  LOCAL_SLURM_DIR=$d
  if [ "$(id -u)" != 0 ]; then LOCAL_SLURM_WHY="not root (slurmd must run as root to start jobs)"; return 1; fi
  local p
  for p in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
    command -v "$p" > /dev/null 2>&1 || PATH=$PATH:/usr/sbin command -v "$p" > /dev/null 2>&1 ||
      { LOCAL_SLURM_WHY="$p is not installed (Debian: munge slurmctld slurmd slurm-client)"; return 1; }
  done
  export PATH=$PATH:/usr/sbin
  mkdir -p "$d/munge" "$d/run" "$d/log" "$d/state" "$d/spool"
  chmod 700 "$d/munge"
  chmod 755 "$d" "$d/run"
  mungekey --create --keyfile="$d/munge/munge.key" > "$d/log/mungekey.out" 2>&1 ||
    { _local_slurm_fail "no munge key could be made" "$d/log/mungekey.out"; return 1; }
  munged --foreground --socket="$d/run/munge.sock" --key-file="$d/munge/munge.key" --seed-file="$d/munge/seed" \
    --log-file="$d/log/munged.log" --pid-file="$d/run/munged.pid" > "$d/log/munged.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  _local_slurm_until 20 test -S "$d/run/munge.sock" ||
    { _local_slurm_fail "munged did not start" "$d/log/munged.log"; return 1; }
  local ctld_port slurmd_port
  ctld_port=$(_local_slurm_free_port) && slurmd_port=$(_local_slurm_free_port) ||
    { _local_slurm_fail "no free TCP port"; return 1; }
  _local_slurm_conf "$d" "$ctld_port" "$slurmd_port"
  export SLURM_CONF=$d/slurm.conf
  slurmctld -D -i -f "$SLURM_CONF" > "$d/log/slurmctld.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  slurmd -D -N ffnode -f "$SLURM_CONF" > "$d/log/slurmd.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  _local_slurm_until 20 scontrol ping ||
    { _local_slurm_fail "slurmctld did not answer" "$d/log/slurmctld.log"; return 1; }
  _local_slurm_until 20 bash -c '[ "$(sinfo --noheader --nodes=ffnode --format=%T)" = idle ]' ||
    { _local_slurm_fail "slurmd did not register its node" "$d/log/slurmd.log"; return 1; }
  return 0
}

# Waits up to $1 seconds until no job is queued or running; returns 1 on time-out.
local_slurm_wait_idle() {
  _local_slurm_until "$1" bash -c '[ -z "$(squeue --noheader --format=%i)" ]'
}

local_slurm_stop() {
  local pid k
  [ ${#LOCAL_SLURM_PIDS[@]} -eq 0 ] && return 0
  if [ -n "${SLURM_CONF:-}" ] && scontrol ping > /dev/null 2>&1; then  # jobs' slurmstepd end with their jobs
    scancel --full --quiet --user="$(id -un)" 2> /dev/null
    local_slurm_wait_idle 10
  fi
  for pid in "${LOCAL_SLURM_PIDS[@]}"; do kill "$pid" 2> /dev/null; done
  for pid in "${LOCAL_SLURM_PIDS[@]}"; do
    for k in $(seq 1 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
  done
  LOCAL_SLURM_PIDS=()
}
