#!/usr/bin/env bash
# Runs every libFuzzer target of build-san/ (share/setup/sanitize.sh builds it) for the given
# seconds each, from the seed corpus in tests/fuzz/corpus/ (copied, so the checkout stays as it
# is). A crash leaves its input as build-san/fuzz/crash-* and fails; turn it into a regression
# test. The mutations start from a fixed seed (FUZZ_SEED, default 1), so CI's short run repeats
# itself; FUZZ_SEED=0 lets libFuzzer pick one, for longer exploring runs.
# Usage: [FUZZ_SEED=N] share/setup/fuzz.sh [seconds per target, default 30]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-30}
seed=${FUZZ_SEED:-1}
work="$top/build-san/fuzz"
mkdir -p "$work"
for target in script vehicle path_csv speed_profile repl flag_values; do
  corpus="$work/corpus_$target"
  mkdir -p "$corpus"
  cp -n "$top/tests/fuzz/corpus/$target/"* "$corpus/" 2>/dev/null || true
  echo "fuzz_$target: ${seconds} s"
  (cd "$work" && "$top/build-san/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -seed="$seed" \
      -max_len=65536 -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 "$corpus" 2>&1 |
      grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|==|SUMMARY)" || true)
  # (Each kind on its own: one ls of the three globs fails, and so said nothing, unless all
  # three kinds were there.)
  failing=$(compgen -G "$work/crash-*"; compgen -G "$work/timeout-*"; compgen -G "$work/oom-*") || true
  if [[ -n "$failing" ]]; then
    echo "fuzz_$target found a failing input: $failing"
    exit 1
  fi
done
