#!/usr/bin/env bash
# Runs one libFuzzer harness for SECONDS from a copy of its corpus: exit 0 with no crash, leak,
# timeout or sanitizer report; prints libFuzzer's last status line (executions, coverage).
# Usage: run_fuzz.sh HARNESS SECONDS SEED_DIR [MORE_SEED_DIRS...]
set -euo pipefail
harness=$1 seconds=$2 seeds=$3
shift 3
work=$(mktemp -d /tmp/erc-fuzz-XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
[ -d "$seeds" ] && cp -r "$seeds"/. "$work/corpus/"
extra=()
[ "$(basename "$harness")" = fuzz_scenario ] && extra=("$@")
cd "$work"  # crash files land here and are shown
rc=0
"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  "$work/corpus" "${extra[@]}" > "$work/log" 2>&1 || rc=$?
grep -E "^#[0-9]+.*(DONE|pulse|NEW|REDUCE)" "$work/log" | tail -1
grep -E "stat::number_of_executed_units" "$work/log" | tail -1 || true
if [ $rc -ne 0 ]; then
  tail -60 "$work/log" >&2
  # The input that failed, kept beside the harness and printed whole (base64), so that a failure
  # seen only in a CI log can be run again: base64 -d > input; HARNESS input.
  keep="$(dirname "$harness")/fuzz-failures"
  mkdir -p "$keep"
  for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
    [ -e "$f" ] || continue
    cp "$f" "$keep/"
    echo "input $(basename "$f") ($(stat -c %s "$f") bytes, kept in $keep), base64:" >&2
    base64 -w 100 "$f" >&2
  done
  exit 1
fi
