#!/usr/bin/env bash
# Configures and builds qpath (Release, warnings as errors) into build/ at the top of the checkout.
# Usage: share/setup/build.sh [extra cmake -D options]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
cmake -S "$top" -B "$top/build" -DCMAKE_BUILD_TYPE=Release -DQPATH_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
cmake --build "$top/build" -j"$(nproc)"
