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
# The array may start above 0 and step (--array=1-100, --array=0-198:2): the tasks, lowest
# first, fly shards 0 to N-1 of N, N the number of tasks (SLURM_ARRAY_TASK_COUNT).
# Arguments: the output folder, then pathsim's path and flags (without --shard, -o and --jobs,
# which this script sets). PATHSIM names the pathsim binary (default: pathsim on PATH). Shard
# tables are campaign/shard_NNNNN.csv, zero-padded so that the shell's * lists them in order.
#SBATCH --job-name=qpath-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=qpath-sweep-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//' >&2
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
# Shards count the tasks from the lowest, by the array's step: --array=1-100 and --array=0-8:2
# (tasks 0, 2, .., 8: shards 0 to 4 of 5) fly every shard once.
min=${SLURM_ARRAY_TASK_MIN:-0}
step=${SLURM_ARRAY_TASK_STEP:-1}
max=${SLURM_ARRAY_TASK_MAX:-$((min + (shards - 1) * step))}
for value in "$SLURM_ARRAY_TASK_ID" "$shards" "$min" "$step" "$max"; do
  case $value in
    '' | *[!0-9]*)
      echo "sweep.sbatch: the array variables are not whole numbers (SLURM_ARRAY_TASK_ID=$SLURM_ARRAY_TASK_ID, COUNT=$shards, MIN=$min, STEP=$step, MAX=$max)" >&2
      exit 2
      ;;
  esac
done
offset=$((SLURM_ARRAY_TASK_ID - min))
# A list of tasks (--array=1,4,9) is not evenly stepped: its shards could not be told apart.
if [ "$step" -lt 1 ] || [ "$shards" -lt 1 ] || [ $((max - min)) -ne $(((shards - 1) * step)) ] ||
  [ "$offset" -lt 0 ] || [ $((offset % step)) -ne 0 ] || [ $((offset / step)) -ge "$shards" ]; then
  echo "sweep.sbatch: task $SLURM_ARRAY_TASK_ID of an array of $shards tasks from $min to $max by $step: expected evenly stepped tasks (sbatch --array=A-B or A-B:STEP)" >&2
  exit 2
fi
shard=$((offset / step))
mkdir -p "$out"
exec "${PATHSIM:-pathsim}" "$@" --shard "$shard/$shards" --jobs "${SLURM_CPUS_PER_TASK:-0}" -q \
  -o "$out/$(printf 'shard_%05d.csv' "$shard")"
