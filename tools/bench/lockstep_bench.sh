#!/usr/bin/env bash
# Benchmark (not a test): the distributed lockstep run (1 erc-world + N erc-agent processes over
# DDS on loopback) against the in-process runner, on the same scenario in the same session.
# Times what the user waits for, launch to exit, beside the world's own run time (start-up,
# then the steps). Usage:
#   tools/bench/lockstep_bench.sh [SCENARIO] [REPEATS]     (build first: deploy/build.sh)
source "$(dirname "$0")/lib.sh"
scenario=${1:-$top/deploy/scenarios/published-pentagon.yaml}
repeats=${2:-5}
domain=${ERC_DOMAIN:-90}
work_dir

run() {  # mode index: writes the summary and the launch-to-exit seconds
  local s=$work/$1-$2.json start end
  start=$(date +%s%N)
  if [ "$1" = inprocess ]; then
    "$build/bin/erc-sim" "$scenario" --summary "$s" --quiet > /dev/null || [ $? -eq 1 ]
  else
    "$build/bin/erc-launch" "$scenario" --domain "$domain" --summary "$s" --quiet > /dev/null || [ $? -eq 1 ]
  fi
  end=$(date +%s%N)
  echo $(((end - start) / 1000)) > "$work/$1-$2.us"
}
for i in $(seq "$repeats"); do run inprocess "$i"; run lockstep "$i"; done

"$py" - "$work" "$repeats" "$(basename "$scenario")" "$(nproc)" <<'PYEOF'
import json, statistics, sys
work, repeats, name, cores = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"scenario {name}, {repeats} runs each, {cores} cores, medians")
print(f"{'mode':<22}{'steps':>7}{'sim s':>8}{'launch to exit':>16}{'x real time':>13}{'start-up':>10}{'per step':>10}")
for mode in ("inprocess", "lockstep"):
    runs = [json.load(open(f"{work}/{mode}-{i}.json")) for i in range(1, repeats + 1)]
    total = statistics.median(int(open(f"{work}/{mode}-{i}.us").read()) / 1e6 for i in range(1, repeats + 1))
    steps = runs[0]["steps"]; sim = runs[0]["travel_time_s"]
    startup = statistics.median(r.get("startup_wall_s", 0.0) for r in runs)
    per_step = statistics.median((r["wall_time_s"] - r.get("startup_wall_s", 0.0)) / steps for r in runs)
    label = "in-process runner" if mode == "inprocess" else "distributed lockstep"
    print(f"{label:<22}{steps:>7}{sim:>8.2f}{total:>14.3f} s{sim / total:>13.1f}{startup:>8.3f} s{per_step * 1e3:>7.2f} ms")
PYEOF
