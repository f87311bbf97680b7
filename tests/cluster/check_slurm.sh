#!/usr/bin/env bash
# share/cluster/sweep.sbatch on a real single-node Slurm: starts a munged, slurmctld and slurmd of
# its own (own folder, munge socket and ports, so that it touches no Slurm or munge already on the
# machine), submits the script as an array job of three tasks, waits for it, merges the shards
# with share/cluster/merge-sweep and compares the table with the same sweep flown at once.
# Usage: check_slurm.sh BUILD_DIR SOURCE_DIR
# Exit 0 when the tables are the same, 1 when not (or when Slurm does not come up within a
# minute), 77 (skipped) when Slurm is not installed or the test does not run as root (slurmd
# needs root; share/setup/install-deps.sh --test installs Slurm).
set -euo pipefail
build=$1
src=$2
export PATH=$PATH:/usr/sbin
for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "check_slurm: $tool not installed: skipped" >&2; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "check_slurm: not root (slurmd needs it): skipped" >&2; exit 77; }

dir=$(mktemp -d /tmp/qpath-slurm.XXXXXX)
chmod 755 "$dir"
pids=()
finish() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$dir"
}
trap finish EXIT
fail() {
  echo "check_slurm: $*" >&2
  tail -n 20 "$dir"/*.log >&2 || true
  exit 1
}

mungekey --create --keyfile="$dir/munge.key"
munged --force --socket="$dir/munge.socket" --key-file="$dir/munge.key" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed"
pids+=("$(cat "$dir/munged.pid")")

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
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
pids+=($!)
slurmd -D -f "$SLURM_CONF" >>"$dir/slurmd.log" 2>&1 &
pids+=($!)
up=no
for _ in $(seq 60); do
  if [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; then up=yes; break; fi
  sleep 1
done
[ $up = yes ] || fail "the node is not idle within a minute"

path=$src/paths/circle.yaml
sweep=(--sweep speed=4:7:1 --sweep pch=on,off)
"$build/apps/pathsim" "$path" "${sweep[@]}" -q -o "$dir/whole.csv"
timeout 180 sbatch --quiet --wait --array=0-2 --cpus-per-task=1 --output="$dir/task-%a.log" \
  --export=ALL,PATHSIM="$build/apps/pathsim" \
  "$src/share/cluster/sweep.sbatch" "$dir/campaign" "$path" "${sweep[@]}" ||
  fail "the array job failed or took more than 3 minutes"
"$src/share/cluster/merge-sweep" -o "$dir/merged.csv" "$dir"/campaign/shard_*.csv
[ "$(ls "$dir"/campaign/shard_*.csv | wc -l)" -eq 3 ] || fail "expected 3 shard tables"
cmp "$dir/whole.csv" "$dir/merged.csv" || fail "the merged shards differ from the whole sweep"
echo "check_slurm: 3 array tasks on a single-node Slurm, merged: the whole sweep's $(($(wc -l <"$dir/whole.csv") - 1)) rows"
