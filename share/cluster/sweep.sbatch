#!/usr/bin/env bash
# One shard of a pathsim sweep per task of a Slurm array job. Submit with as many tasks as
# shards; every task flies its contiguous slice of the sweep on its own cores:
#
#   sbatch --array=0-99 share/cluster/sweep.sbatch campaign paths/race_track.yaml \
#       --turbulence 0.5 --sweep speed=4:13.75:0.25 --sweep seed=1:125 --sweep pch=on,off
#   # ... when all are done (or: sbatch --dependency=afterok:JOBID ...):
#   share/cluster/merge-sweep -o campaign/sweep.csv campaign/shard_*.csv
#   pathsim --envelope-of campaign/sweep.csv --envelope campaign/envelope.csv --plot campaign
#
# Arguments: the output folder, then pathsim's path and flags (without --shard, -o and --jobs,
# which this script sets). PATHSIM names the pathsim binary (default: pathsim on PATH). Shard
# tables are campaign/shard_NNNNN.csv, zero-padded so that the shell's * lists them in order.
#SBATCH --job-name=qpath-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=qpath-sweep-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out=$1
shift
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "sweep.sbatch: not a Slurm array task: submit with sbatch --array=0-N" >&2
  exit 2
fi
shards=$SLURM_ARRAY_TASK_COUNT
for flag in "$@"; do
  case $flag in
    --shard | --shard=* | -o | -o* | --output | --output=* | -j | -j* | --jobs | --jobs=*)
      echo "sweep.sbatch: $flag: this script sets --shard, -o and --jobs itself" >&2
      exit 2
      ;;
  esac
done
# Arrays may start above 0 (--array=1-100): shards count from the lowest task.
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
mkdir -p "$out"
exec "${PATHSIM:-pathsim}" "$@" --shard "$shard/$shards" --jobs "${SLURM_CPUS_PER_TASK:-0}" -q \
  -o "$out/$(printf 'shard_%05d.csv' "$shard")"
