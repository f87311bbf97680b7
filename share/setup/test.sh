#!/usr/bin/env bash
# Set-up command 2: install the dependencies (with the single-node Slurm one test starts), build,
# and run the whole test suite with ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$here/install-deps.sh" --test
"$here/build.sh"
ctest --test-dir "$top/build" --output-on-failure -j"$(nproc)" --timeout 600
