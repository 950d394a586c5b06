#!/usr/bin/env bash
# The tracked sensed bodies (controller.track_sensed_robots, preset safe-tracked) under late
# robot-robot links, in-process (docs/faults.md, Tracking the sensed bodies):
#   fault-sweep-tracked.md   the loss x delay sweep of fault_sweep.sh (every robot-robot link,
#                            jitter +-20 ms, 100 trials per cell) with safe-tracked
#   fault-slow-links.md      20 % loss with 300 +- 50 ms, and bursty 30 % loss (mean burst 8)
#                            with 200 +- 100 ms, at seed 31, safe and safe-tracked
# About 2 minutes on 2 cores. Usage: tools/research/results/tracked_bodies.sh [RUNS_DIR]   (build first)
source "$(dirname "$0")/lib.sh"
out=${1:-$top/runs/results}
exp=$bin/erc-experiment
shapes=("$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml")
mkdir -p "$out"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe-tracked --trials 100 --jitter 0.3 --inprocess \
  --set 'faults.network[0].from=robots' --set 'faults.network[0].to=robots' --set 'faults.network[0].jitter_ms=20' \
  --sweep 'faults.network[0].loss=0,0.1,0.2,0.3,0.5' --sweep 'faults.network[0].delay_ms=0,50,100,200,300' \
  --out "$out/fault-sweep-tracked" --quiet > "$res/fault-sweep-tracked.md"
robots=(--set 'faults.network[0].from=robots' --set 'faults.network[0].to=robots')
{
  "$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-tracked --trials 100 --jitter 0.3 --seed 31 \
    --inprocess "${robots[@]}" --set 'faults.network[0].loss=0.2' --set 'faults.network[0].delay_ms=300' \
    --set 'faults.network[0].jitter_ms=50' --out "$out/fault-slow-links" --quiet
  echo
  "$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-tracked --trials 100 --jitter 0.3 --seed 31 \
    --inprocess "${robots[@]}" --set 'faults.network[0].loss=0.3' --set 'faults.network[0].burst_len=8' \
    --set 'faults.network[0].delay_ms=200' --set 'faults.network[0].jitter_ms=100' --out "$out/fault-bursty-links" --quiet
} > "$res/fault-slow-links.md"
cat "$res/fault-slow-links.md"
