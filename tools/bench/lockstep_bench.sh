#!/usr/bin/env bash
# Benchmark (not a test): wall time and steps per second of the distributed lockstep run
# (1 erc-world + N erc-agent processes over DDS on loopback) against the in-process runner,
# on the same scenario in the same session. Usage:
#   tools/bench/lockstep_bench.sh [SCENARIO] [REPEATS]     (build first: deploy/build.sh)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
scenario=${1:-$top/deploy/scenarios/published-vshape.yaml}
repeats=${2:-3}
domain=${ERC_DOMAIN:-90}
work=$(mktemp -d /tmp/erc-bench-XXXXXX)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

run() {  # mode index
  local s=$work/$1-$2.json
  if [ "$1" = inprocess ]; then
    "$build/tools/erc-sim" "$scenario" --summary "$s" --quiet || [ $? -eq 1 ]
  else
    "$build/tools/erc-launch" "$scenario" --domain "$domain" --summary "$s" --quiet > /dev/null || [ $? -eq 1 ]
  fi
}
for i in $(seq "$repeats"); do run inprocess "$i"; run lockstep "$i"; done

"$py" - "$work" "$repeats" "$(basename "$scenario")" "$(nproc)" <<'PYEOF'
import json, statistics, sys
work, repeats, name, cores = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"scenario {name}, {repeats} runs each, {cores} cores")
print(f"{'mode':<22}{'steps':>7}{'sim s':>8}{'wall s (median)':>17}{'steps/s':>10}{'x real time':>13}")
rows = {}
for mode in ("inprocess", "lockstep"):
    runs = [json.load(open(f"{work}/{mode}-{i}.json")) for i in range(1, repeats + 1)]
    steps = runs[0]["steps"]; sim = runs[0]["travel_time_s"]
    wall = statistics.median(r["wall_time_s"] for r in runs)
    rows[mode] = wall
    label = "in-process runner" if mode == "inprocess" else "distributed lockstep"
    print(f"{label:<22}{steps:>7}{sim:>8.2f}{wall:>17.3f}{steps / wall:>10.0f}{sim / wall:>13.1f}")
print(f"distributed / in-process wall time: {rows['lockstep'] / rows['inprocess']:.0f}x")
PYEOF
