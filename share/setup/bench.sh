#!/usr/bin/env bash
# Install, build (Release) and run the benchmarks, then print where qpath stands against its
# speed and memory targets, measured and target side by side; the same table as JSON into
# build/perf.json (or the file given as the first argument). Takes about three minutes. One run on
# this machine as it is: on shared machines compare the figures of one run, not of two.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
json=${1:-$top/build/perf.json}
"$here/install-deps.sh"
"$here/build.sh"
exec /usr/bin/python3 "$top/tests/bench/perf_table.py" "$top/build" --json "$json"
