#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer, then a short
# libFuzzer run of every parser (tests/fuzz), in build-san/ (clang; no benchmarks). CI runs it
# after the main test suite. Usage: share/setup/sanitize.sh [seconds per fuzz target, default 30]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-30}
# The tests' own code at -O1 without line tables (the library keeps -O3 -g1, the code under test):
# a third less of their compile time, and ASan's reports still name every function.
cmake -S "$top" -B "$top/build-san" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
      -DQPATH_SANITIZE=address,undefined -DQPATH_BUILD_FUZZERS=ON -DQPATH_BUILD_BENCHMARKS=OFF \
      -DBUILD_SHARED_LIBS=OFF -DQPATH_BUILD_PYTHON=OFF \
      -DCMAKE_CXX_FLAGS="-g1" -DQPATH_TEST_COMPILE_OPTIONS="-O1;-g0" >/dev/null
cmake --build "$top/build-san" -j"$(nproc)"
# The Node reader of the MCAP fixtures and the single-node Slurm need nothing from the sanitizers,
# and the install check needs the shared library of the main build: the main suite runs them. The
# five slowest cases (60 to 110 s each under ASan, over a third of the sanitizer run; measured
# 2026-12-17) also run only in the main suite: each repeats, at scale, code that faster cases here
# cover too (progress on a pty, the design velocity's brute-force bisection, the fit of every
# example and of the 3D example, the end-to-end mission waypoints).
skip='mcap_node_check|install_and_consume|slurm_array_check|progress on a terminal only|agrees with a brute-force'
skip+='|every example keeps its geometry|a 3D path with ramps and a helix|legs within the chord'
skip+='|flights done and the time left'  # the sweep's progress on a pty: 60 s under ASan
# The sweep's command-line cases that start dozens of pathsim processes (40 s and 22 s under
# ASan; test_sweep runs the same sweeps in-process on several threads here), and the seeded fit
# of commands between samples (43 s; the other fit cases run here).
skip+='|shards merge into the whole table|a flight.s row is the same alone'
skip+='|commands that start between samples keep the margin'
# Three seeded cases of jerk-limited plans ending at rest (24 plans of the gate course and the
# race track; 50, 33 and 24 s under ASan, measured 2026-12-25): the plan from hover to hover, its
# check and its motion in time run here in the smaller seeded cases (3D paths, end speeds).
skip+='|an end in hover under a jerk limit is met|plans that end at rest arrive'
skip+='|an accel-only profile that ends in hover arrives'
# The solver's search far off with and without finish_unmet (34 s under ASan, measured
# 2026-12-25; the near searches and the other solves run here), and every example plotted
# through gnuplot (16 s; the plot's failures and outputs run here).
skip+='|without finish_unmet, a search far off|plots every example, non-empty'
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$top/build-san" --output-on-failure -j"$(nproc)" --timeout 900 -E "$skip"
"$top/share/setup/fuzz.sh" "$seconds"
