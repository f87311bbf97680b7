#!/usr/bin/env bash
# Set-up command 1: install the dependencies, build, and run the main job on the example race
# track (paths/race_track.yaml) with the paper's vehicle (share/vehicles/hummingbird.yaml):
#   1. pathc     compile the path                       -> race_track_path.csv, .mcap
#   2. pathcheck maximum design velocity; check at 9 m/s -> race_track_check_9mps.csv
#   3. pathsim   fly it at 12 m/s commanded, more than the thrust allows, with and without
#                pseudo control hedging  -> race_track_flight_pch.csv and .mcap, ..._nopch.csv
#   4. pathcheck a jerk-limited speed profile from hover to hover, its trajectory in time and a
#                QGroundControl mission (origin: the PX4 SITL default, Zurich); pathsim flies
#                the profile -> race_track_profile.csv, _trajectory.csv and .mcap (a ROS 2
#                bag), race_track.plan, race_track_flight_profile.csv
#   5. pathsim   the flight envelope: 300 flights (6 to 13 m/s, PCH on and off, 10 seeds of
#                0.2 m/s turbulence) in parallel -> race_track_sweep.csv, _envelope.csv;
#                and a 2.5 m flip loop (paths/flip_loop.yaml) at 6 m/s, 2.5 times its v_max,
#                hedged alone and with the preview -> flip_loop_hedged.csv, _preview.csv
#   6. plots (PNG and SVG) of all of it                  -> plots/
#   7. the same flight from Python (module qpath, matplotlib) -> plots/race_track_python.png
# into the folder qpath-out/ (or the folder given as the first argument), with the summaries in
# summary.txt.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
out=${1:-qpath-out}
"$here/install-deps.sh"
"$here/build.sh"
mkdir -p "$out/plots"
bin="$top/build/apps"
plot="$top/share/plot/qpath-plot"
script="$top/paths/race_track.yaml"
vehicle="$top/share/vehicles/hummingbird.yaml"
summary="$out/summary.txt"
: > "$summary"
say() { echo "== $*" | tee -a "$summary" >&2; }
# Runs a tool with its messages on the terminal and in the summary; pathcheck's exit code 1
# (infeasible) is a result, not a failure.
run() { "$@" 2>&1 | tee -a "$summary" >&2; }

say "pathc: compile $script"
run "$bin/pathc" "$script" -o "$out/race_track_path.csv"
"$bin/pathc" -q "$script" -o "$out/race_track_path.mcap"

say "pathcheck: maximum design velocity for $vehicle"
run "$bin/pathcheck" "$out/race_track_path.csv" --vehicle "$vehicle" --vmax
say "pathcheck: check at 9 m/s"
run "$bin/pathcheck" "$out/race_track_path.csv" --vehicle "$vehicle" --speed 9 \
  -o "$out/race_track_check_9mps.csv"

say "pathsim: fly at 12 m/s commanded, with and without pseudo control hedging"
run "$bin/pathsim" "$out/race_track_path.csv" --vehicle "$vehicle" --speed 12 --compare \
  -o "$out/race_track_flight_pch.csv" --output-off "$out/race_track_flight_nopch.csv"

"$bin/pathsim" -q "$out/race_track_path.csv" --vehicle "$vehicle" --speed 12 \
  -o "$out/race_track_flight_pch.mcap"

say "pathcheck: a profile from hover to hover (jerk <= 4 m/s^3), its trajectory and a QGroundControl mission"
run "$bin/pathcheck" "$out/race_track_path.csv" --vehicle "$vehicle" --start-speed 0 \
  --end-speed 0 --jerk-max 4 --profile-out "$out/race_track_profile.csv" \
  --trajectory "$out/race_track_trajectory.csv" --yaw align
"$bin/pathcheck" -q "$out/race_track_path.csv" --vehicle "$vehicle" \
  --profile-in "$out/race_track_profile.csv" --trajectory "$out/race_track.plan" \
  --origin 47.397742,8.545594,488
"$bin/pathcheck" -q "$out/race_track_path.csv" --vehicle "$vehicle" --yaw align \
  --profile-in "$out/race_track_profile.csv" --trajectory "$out/race_track_trajectory.mcap"
say "pathsim: fly the profile from hover to hover"
run "$bin/pathsim" "$out/race_track_path.csv" --vehicle "$vehicle" \
  --profile-in "$out/race_track_profile.csv" -o "$out/race_track_flight_profile.csv"

say "pathsim: the flight envelope, 6 to 13 m/s, PCH on and off, 10 turbulence seeds (300 flights)"
run "$bin/pathsim" "$out/race_track_path.csv" --vehicle "$vehicle" --turbulence 0.2 \
  --sweep speed=6:13:0.5 --sweep pch=on,off --sweep seed=1:10 -o "$out/race_track_sweep.csv" \
  --envelope "$out/race_track_envelope.csv" --plot "$out/plots"

say "pathsim: a flip loop at 2.5 times its v_max, hedging alone, then with the preview"
run "$bin/pathsim" "$top/paths/flip_loop.yaml" --vehicle "$vehicle" --speed 6 \
  -o "$out/flip_loop_hedged.csv"
run "$bin/pathsim" "$top/paths/flip_loop.yaml" --vehicle "$vehicle" --speed 6 --preview \
  -o "$out/flip_loop_preview.csv"

say "plots"
"$plot" path "$out/race_track_path.csv" "$out/plots/race_track_path" "race track"
"$plot" check "$out/race_track_check_9mps.csv" "$out/plots/race_track_check_9mps" \
  "race track at 9 m/s, hummingbird"
"$plot" sim "$out/race_track_flight_pch.csv" "$out/plots/race_track_flight" \
  "race track, 12 m/s commanded, hummingbird" "$out/race_track_flight_nopch.csv" "PCH" "no PCH"
"$plot" sim "$out/flip_loop_preview.csv" "$out/plots/flip_loop_flight" \
  "flip loop, 6 m/s commanded, hummingbird" "$out/flip_loop_hedged.csv" "preview" "hedging alone"
"$plot" trajectory "$out/race_track_trajectory.csv" "$out/plots/race_track" \
  "race track from hover to hover, jerk <= 4 m/s^3, hummingbird"

if ls "$top"/build/lib/python/qpath*.so >/dev/null 2>&1; then
  say "python: compile, check, fly and plot from the module qpath"
  PYTHONPATH="$top/build/lib/python" MPLBACKEND=Agg /usr/bin/python3 \
    "$top/share/python/fly_race_track.py" "$out/plots" 2>&1 | tee -a "$summary" >&2
fi

say "wrote $(cd "$out" && pwd):"
(cd "$out" && ls -1 . plots) | tee -a "$summary" >&2
