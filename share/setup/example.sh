#!/usr/bin/env bash
# Set-up command 1: install the dependencies, build, and run the main job on an example path:
# compile paths/race_track.yaml, and write the path (CSV), its summary and plots (PNG, SVG) into
# the folder qpath-out/ (or the folder given as the first argument).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
out=${1:-qpath-out}
"$here/install-deps.sh"
"$here/build.sh"
mkdir -p "$out"
bin="$top/build/apps"
script="$top/paths/race_track.yaml"

echo "== pathc: compile $script" >&2
"$bin/pathc" "$script" -o "$out/race_track_path.csv" 2>&1 | tee "$out/race_track_summary.txt" >&2
echo "== plots of the path" >&2
"$top/share/plot/qpath-plot" path "$out/race_track_path.csv" "$out/plots/race_track_path" race_track

echo "== wrote $(cd "$out" && pwd):" >&2
ls -l "$out" >&2
