#!/usr/bin/env bash
# Runs every libFuzzer target of build-san/ (share/setup/sanitize.sh builds it) for the given
# seconds each, from the seed corpus in tests/fuzz/corpus/ (copied, so the checkout stays as it
# is), side by side, one a core. A crash leaves its input as build-san/fuzz/<target>-crash-* and
# fails; turn it into a regression test. The mutations start from a fixed seed (FUZZ_SEED,
# default 1), so CI's short run repeats itself; FUZZ_SEED=0 lets libFuzzer pick one, for longer
# exploring runs. A target that exits with an error fails the run too (exit 1); a target not
# built is exit 2.
# Usage: [FUZZ_SEED=N] share/setup/fuzz.sh [seconds per target, default 30]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-30}
seed=${FUZZ_SEED:-1}
work="$top/build-san/fuzz"
mkdir -p "$work"
# Targets run side by side, one a core. Each writes libFuzzer's output to fuzz/fuzz_TARGET.out as
# it runs (follow a long run there) and its exit status to fuzz_TARGET.status; the summaries are
# printed in order at the end.
fuzz_one() {
  local target=$1 corpus="$work/corpus_$1" status=0
  mkdir -p "$corpus"
  cp -n "$top/tests/fuzz/corpus/$target/"* "$corpus/" 2>/dev/null || true
  (cd "$work" && "$top/build-san/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -seed="$seed" \
      -max_len=65536 -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 \
      -artifact_prefix="$work/$target-" "$corpus" > "$work/fuzz_$target.out" 2>&1) || status=$?
  echo "$status" > "$work/fuzz_$target.status"
}
targets=(script vehicle path_csv speed_profile repl flag_values)
for target in "${targets[@]}"; do
  [ -x "$top/build-san/tests/fuzz/fuzz_$target" ] || {
    echo "fuzz.sh: no build-san/tests/fuzz/fuzz_$target: build it first (share/setup/sanitize.sh)" >&2
    exit 2
  }
done
for target in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= $(nproc))); do wait -n || true; done
  fuzz_one "$target" &
done
wait
failed=()
for target in "${targets[@]}"; do
  echo "fuzz_$target: ${seconds} s"
  grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|==|SUMMARY)" "$work/fuzz_$target.out" || true
  status=$(cat "$work/fuzz_$target.status")
  [ "$status" = 0 ] || failed+=("fuzz_$target (exit $status; its output: build-san/fuzz/fuzz_$target.out)")
done
# (Each kind on its own: one ls of the globs fails, and so said nothing, unless all kinds were
# there. The names before 2026-12-25 had no target: crash-*, which these match too.)
failing=$(compgen -G "$work/*crash-*"; compgen -G "$work/*timeout-*"; compgen -G "$work/*oom-*"
          compgen -G "$work/*leak-*") || true
if [[ -n "$failing" ]]; then
  echo "fuzzing found a failing input: $failing"
  exit 1
fi
if ((${#failed[@]})); then
  echo "fuzzing failed: ${failed[*]}"
  exit 1
fi
