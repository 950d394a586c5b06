#!/usr/bin/env bash
# The longer fuzzing run (not a test): builds the libFuzzer harnesses with ASan and UBSan in
# build-sanitize/ (as deploy/run-tests.sh does), then runs each for SECONDS from a corpus kept in
# build-sanitize/fuzz-corpus/<harness> (seeded from tests/fuzz/corpus, growing from run to run),
# and prints one row per harness: executions, coverage, corpus size, crashes.
# Usage: tests/fuzz/fuzz.sh [SECONDS=600] [HARNESS...]   (default: every harness)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${ERC_SANITIZE_BUILD_DIR:-$top/build-sanitize}
seconds=${1:-600}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scenario override hosts faults wire)
bash "$top/deploy/build-sanitize.sh"
printf '%-10s %12s %10s %10s %8s %s\n' harness executions coverage features corpus result
for h in "${harnesses[@]}"; do
  corpus=$build/fuzz-corpus/$h
  mkdir -p "$corpus" "$build/fuzz-crashes/$h"
  [ -d "$top/tests/fuzz/corpus/$h" ] && cp -rn "$top/tests/fuzz/corpus/$h"/. "$corpus/"
  seeds=()
  [ "$h" = scenario ] && seeds=("$top/deploy/scenarios")
  rc=0
  (cd "$build/fuzz-crashes/$h" && "$build/tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 "$corpus" "${seeds[@]}" > "$build/fuzz-$h.log" 2>&1) || rc=$?
  last=$(grep -E "^#[0-9]+" "$build/fuzz-$h.log" | tail -1)
  execs=$(grep -oE "stat::number_of_executed_units: [0-9]+" "$build/fuzz-$h.log" | grep -oE "[0-9]+$" || echo "?")
  cov=$(echo "$last" | grep -oE "cov: [0-9]+" | grep -oE "[0-9]+" || echo "?")
  ft=$(echo "$last" | grep -oE "ft: [0-9]+" | grep -oE "[0-9]+" || echo "?")
  files=$(find "$corpus" -type f | wc -l)
  result=ok
  [ $rc -eq 0 ] || result="FAILED (see $build/fuzz-$h.log, inputs in $build/fuzz-crashes/$h)"
  printf '%-10s %12s %10s %10s %8s %s\n' "$h" "$execs" "$cov" "$ft" "$files" "$result"
done
