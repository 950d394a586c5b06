#!/usr/bin/env bash
# Starts the 5-robot realtime swarm N times in a row and counts the start-ups that fail (a world
# or agent that never hears the others: outcome agent_lost "(start-up)", or no summary at all).
# Each run is cut short after a second of simulated time: only the start matters. Also counts
# the runs in which a process crashed (killed by a signal it did not ask for, or a failed
# assertion, as Debian's Fast DDS keeps its asserts). Runs inside a private network namespace
# with only loopback when the machine allows.
# Usage: tools/bench/startup_stress.sh [RUNS=200] [SCENARIO] [DOMAIN=150]   (build first)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
runs=${1:-200}
scenario=${2:-$top/deploy/scenarios/safe-pentagon.yaml}
domain=${3:-150}
if [ -z "${ERC_ISOLATED:-}" ] && unshare -n true 2> /dev/null; then
  export ERC_ISOLATED=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
crashed=0
slowest=0
for i in $(seq 1 "$runs"); do
  rm -f "$work/summary.json"
  "$build/tools/erc-launch" "$scenario" --clock realtime --time-scale 4 --set time.limit_s=1 \
    --domain "$domain" --summary "$work/summary.json" --quiet > "$work/out" 2>&1 || true
  verdict=$(python3 - "$work/summary.json" <<'PYEOF'
import json, sys
try:
    s = json.load(open(sys.argv[1]))
except (OSError, ValueError):
    print("fail no summary")
    sys.exit()
bad = s["outcome"] == "agent_lost" and "start-up" in s.get("reason", "")
print("%s %.3f %s" % ("fail" if bad else "ok", s.get("startup_wall_s", 0.0), s.get("reason", "")))
PYEOF
)
  set -- $verdict
  if grep -q "killed by signal\|Assertion\|Aborted" "$work/out"; then
    crashed=$((crashed + 1))
    echo "run $i: a process crashed:"
    grep "killed by signal\|Assertion\|Aborted" "$work/out" | sed 's/^/    /' | head -5
  fi
  if [ "$1" = fail ]; then
    failed=$((failed + 1))
    echo "run $i: start-up failed: ${verdict#fail }"
    sed 's/^/    /' "$work/out" | tail -20
  else
    slowest=$(python3 -c "print(max($slowest, $2))")
  fi
  printf '\r%d/%d runs, %d failed' "$i" "$runs" "$failed" >&2
done
echo >&2
echo "$runs realtime start-ups of $(basename "$scenario"): $failed failed, $crashed with a crashed process; slowest start-up $slowest s"
[ "$failed" -eq 0 ] && [ "$crashed" -eq 0 ]
