#!/usr/bin/env bash
# share/cluster/sweep.sbatch on a real single-node Slurm: starts a munged, slurmctld and slurmd of
# its own (own folder, munge socket and ports, so that it touches no Slurm or munge already on the
# machine), submits the script as array jobs of three tasks (0-2, and stepped: 1-5:2), waits for
# each, merges the shards with share/cluster/merge-sweep and compares the table with the same
# sweep flown at once.
# Usage: check_slurm.sh BUILD_DIR SOURCE_DIR
# Exit 0 when the tables are the same, 1 when not (or when Slurm does not come up within a
# minute, or the job is not done within two), 77 (skipped) when Slurm is not installed or the test does not run as root (slurmd
# needs root; share/setup/install-deps.sh --test installs Slurm).
set -euo pipefail
build=$1
src=$2
export PATH=$PATH:/usr/sbin
for tool in munged mungekey slurmctld slurmd sbatch sinfo squeue scancel; do
  command -v "$tool" >/dev/null || { echo "check_slurm: $tool not installed: skipped" >&2; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "check_slurm: not root (slurmd needs it): skipped" >&2; exit 77; }

dir=$(mktemp -d /tmp/qpath-slurm.XXXXXX)
chmod 755 "$dir"
job=""
daemons=()  # slurmd, slurmctld, munged: stopped in this order
finish() {
  set +e
  [ -n "$job" ] && timeout 10 scancel "$job" 2>/dev/null
  for pid in "${daemons[@]}"; do
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  pkill -9 -f -- "$dir" 2>/dev/null  # a task a stopped controller could not cancel
  rm -rf "$dir" 2>/dev/null || true
}
trap finish EXIT
fail() {
  echo "check_slurm: $*" >&2
  tail -n 20 "$dir"/*.log >&2 || true
  exit 1
}
# Whether every daemon started is still running.
alive() {
  for pid in "${daemons[@]}"; do kill -0 "$pid" 2>/dev/null || return 1; done
}

mungekey --create --keyfile="$dir/munge.key"
munged --force --socket="$dir/munge.socket" --key-file="$dir/munge.key" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed"
daemons=("$(cat "$dir/munged.pid")")

host=$(hostname -s)
# Two free ports below the kernel's ephemeral range (32768 and up), so that no connection of
# another program takes them meanwhile.
port=""
for _ in $(seq 20); do
  try=$((10000 + RANDOM % 20000))
  if ! ss -Hltn "( sport = :$try or sport = :$((try + 1)) )" 2>/dev/null | grep -q .; then
    port=$try
    break
  fi
done
[ -n "$port" ] || fail "no free pair of ports"
mkdir -p "$dir/state" "$dir/spool"
cat >"$dir/slurm.conf" <<CONF
ClusterName=qpathtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -D -f "$SLURM_CONF" >>"$dir/slurmctld.log" 2>&1 &
daemons=("$!" "${daemons[@]}")
slurmd -D -f "$SLURM_CONF" >>"$dir/slurmd.log" 2>&1 &
daemons=("$!" "${daemons[@]}")
up=no
deadline=$((SECONDS + 60))
while ((SECONDS < deadline)); do
  alive || fail "a Slurm daemon stopped"
  if [ "$(timeout 5 sinfo -h -o %T 2>/dev/null)" = idle ]; then up=yes; break; fi
  sleep 1
done
[ $up = yes ] || fail "the node is not idle within a minute"

path=$src/paths/circle.yaml
sweep=(--sweep speed=4:7:1 --sweep pch=on,off)
"$build/apps/pathsim" "$path" "${sweep[@]}" -q -o "$dir/whole.csv"
# Each array as one job of three tasks: 0-2, and a stepped one, 1-5:2 (tasks 1, 3, 5: the script
# used to ask for shards 0, 2 and 4 of 3 there, and shard 1 was never flown).
for array in 0-2 1-5:2; do
  campaign=$dir/campaign_${array//[:-]/_}
  job=$(sbatch --parsable --array="$array" --cpus-per-task=1 --output="$dir/task-%A-%a.log" \
    --export=ALL,PATHSIM="$build/apps/pathsim" \
    "$src/share/cluster/sweep.sbatch" "$campaign" "$path" "${sweep[@]}") ||
    fail "sbatch refused the job (--array=$array)"
  job=${job%%;*}  # (the cluster's name may follow)
  # Done when the queue no longer has it (2 minutes at most; the three tasks take seconds).
  deadline=$((SECONDS + 120))
  while :; do
    alive || fail "a Slurm daemon stopped"
    [ -n "$(timeout 5 squeue -h -j "$job" 2>/dev/null)" ] || break
    ((SECONDS < deadline)) || fail "the array job --array=$array is still queued or running after 2 minutes"
    sleep 1
  done
  alive || fail "a Slurm daemon stopped"
  shards=("$campaign"/shard_*.csv)
  [ ${#shards[@]} -eq 3 ] && [ -s "${shards[2]}" ] ||
    fail "--array=$array: expected 3 shard tables, got ${shards[*]} ($(cat "$dir"/task-*.log 2>/dev/null | tail -3))"
  "$src/share/cluster/merge-sweep" -o "$dir/merged.csv" "${shards[@]}" || fail "merge-sweep failed (--array=$array)"
  cmp "$dir/whole.csv" "$dir/merged.csv" || fail "--array=$array: the merged shards differ from the whole sweep"
done
echo "check_slurm: arrays 0-2 and 1-5:2 of 3 tasks on a single-node Slurm, merged: the whole sweep's $(($(wc -l <"$dir/whole.csv") - 1)) rows"
