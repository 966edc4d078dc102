#!/usr/bin/env bash
# A one-node Slurm cluster on localhost, for the check of docs/explore/slurm-explore.sh
# (sim/check_slurm.sh sources this file). Slurm 22.05 and munge from the system packages:
#
#   source sim/slurm-cluster.sh
#   cluster_start DIR     # munged, slurmctld and slurmd (2 CPUs) with state, spool, logs in DIR
#   ...sbatch, squeue, scontrol (SLURM_CONF points at DIR/slurm.conf)...
#   cluster_stop          # stops the three daemons it started, by their process ids
#
# Only loopback: the controller and the node listen on 127.0.0.1, on two free ports picked at
# start (so that two clusters on one machine do not meet). No accounting, no job completion
# log, no cgroups (ProctrackType=proctrack/linuxproc, TaskPlugin=task/none), SlurmUser=root: a
# cluster for one check, not for users.

# The packages, installed when a command is missing (CI machines start without them).
cluster_install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then
    return 0
  fi
  echo "installing slurm-wlm and munge (apt)" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null && apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null; }
}

# Two free TCP ports on the loopback interface.
free_ports() {
  python3 -c '
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in ss))'
}

cluster_pids=()

cluster_stop() {
  local pid
  # Jobs still running (a check that failed or timed out) first, so that no job step outlives
  # the node daemon.
  if [ ${#cluster_pids[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ]; then
    scancel --user="$(id -un)" 2>/dev/null || true
    wait_for '[ -z "$(squeue -h 2>/dev/null)" ]' 15 || true
  fi
  for pid in "${cluster_pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${cluster_pids[@]}"; do
    # Up to 10 s each, then for good.
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$pid" 2>/dev/null || true
  done
  cluster_pids=()
}

# Waits up to $2 s for the command $1 to succeed.
wait_for() {
  local deadline=$(( $(date +%s) + $2 ))
  until eval "$1" >/dev/null 2>&1; do
    [ "$(date +%s)" -lt "$deadline" ] || return 1
    sleep 0.2
  done
}

cluster_start() {
  local dir="$1" ports ctld_port slurmd_port
  cluster_install
  mkdir -p "$dir"/{state,spool,log,munge}
  chmod 700 "$dir" "$dir/munge"
  read -r ctld_port slurmd_port < <(free_ports)
  # munge: its own key, socket, pid and seed files in DIR, so the system's munge is untouched.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --foreground --force --socket="$dir/munge/munge.sock" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log" 2>>"$dir/log/munged.err" &
  cluster_pids+=($!)
  wait_for "test -S '$dir/munge/munge.sock'" 10 || { echo "munged did not start" >&2; return 1; }
  cat > "$dir/slurm.conf" <<EOF
ClusterName=simcheck
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=2 State=UNKNOWN
PartitionName=check Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -D -i -f "$SLURM_CONF" >>"$dir/log/slurmctld.out" 2>&1 &
  cluster_pids+=($!)
  slurmd -D -N localhost -f "$SLURM_CONF" >>"$dir/log/slurmd.out" 2>&1 &
  cluster_pids+=($!)
  if ! wait_for "sinfo -h -N -o '%T' | grep -qx idle" 30; then
    echo "the node did not come up; logs in $dir/log:" >&2
    tail -n 20 "$dir"/log/slurmctld.log "$dir"/log/slurmd.log >&2 || true
    return 1
  fi
}
