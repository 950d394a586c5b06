#!/usr/bin/env bash
# What ERC loses when a robot hears only the peers within communication range
# (sensing.comm_range_m): the paper's two shapes with the safe preset, 100 jittered trials per
# range, in-process; and the open-field scale swarms of 25, 50 and 100 robots, one run each.
# About a minute on 2 cores. Usage: tools/research/results/comm_range.sh [RUNS_DIR]   (build first)
source "$(dirname "$0")/lib.sh"
out=${1:-$top/runs/results}
mkdir -p "$out"
"$bin/erc-experiment" --scenario "$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml" \
  --controller erc --preset safe --trials 100 --jitter 0.3 --inprocess --sweep 'sensing.comm_range_m=0,1.5,2,3,5' \
  --out "$out/comm-range" --quiet > "$res/comm-range.md"
{
  echo
  echo "| open field | comm_range_m | outcome | travel time (s) | order | min robot distance (m) |"
  echo "|---|---|---|---|---|---|"
  for n in 25 50 100; do
    for r in 0 2 3 5; do
      "$bin/erc-sim" "$top/deploy/scenarios/open-$n.yaml" --set "sensing.comm_range_m=$r" --summary "$out/open-$n-$r.json" --quiet > /dev/null || true
      "$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); print("| open-%s | %s | %s | %.2f | %.4f | %.3f |" % (sys.argv[2], sys.argv[3], d["outcome"], d["travel_time_s"], d["order_polarization"], d["min_robot_distance_m"]))' \
        "$out/open-$n-$r.json" "$n" "$r"
    done
  done
} >> "$res/comm-range.md"
cat "$res/comm-range.md"
