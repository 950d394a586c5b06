#!/usr/bin/env bash
# What the tracked sensed bodies (controller.track_sensed_robots, in the safe preset) do under late
# robot-robot links, in-process (docs/faults.md, Tracking the sensed bodies):
#   fault-sweep-no-tracking.md  the loss x delay sweep of fault_sweep.sh (every robot-robot link,
#                               jitter +-20 ms, 100 trials per cell) with the ablation
#                               safe-no-tracking, beside fault-sweep.md's safe
#   fault-slow-links.md         20 % loss with 300 +- 50 ms, and bursty 30 % loss (mean burst 8)
#                               with 200 +- 100 ms, at seed 31 (the tracking was tuned on seed 1),
#                               safe and safe-no-tracking
# About 2 minutes on 2 cores. Usage: tools/research/results/tracked_bodies.sh [RUNS_DIR]   (build first)
source "$(dirname "$0")/lib.sh"
out=${1:-$top/runs/results}
exp=$bin/erc-experiment
shapes=("$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml")
mkdir -p "$out"
robots=(--set 'faults.network[0].from=robots' --set 'faults.network[0].to=robots')
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe-no-tracking --trials 100 --jitter 0.3 --inprocess \
  "${robots[@]}" --set 'faults.network[0].jitter_ms=20' \
  --sweep 'faults.network[0].loss=0,0.1,0.2,0.3,0.5' --sweep 'faults.network[0].delay_ms=0,50,100,200,300' \
  --out "$out/fault-sweep-no-tracking" --quiet > "$res/fault-sweep-no-tracking.md"
{
  "$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-no-tracking --trials 100 --jitter 0.3 --seed 31 \
    --inprocess "${robots[@]}" --set 'faults.network[0].loss=0.2' --set 'faults.network[0].delay_ms=300' \
    --set 'faults.network[0].jitter_ms=50' --out "$out/fault-slow-links" --quiet
  echo
  "$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-no-tracking --trials 100 --jitter 0.3 --seed 31 \
    --inprocess "${robots[@]}" --set 'faults.network[0].loss=0.3' --set 'faults.network[0].burst_len=8' \
    --set 'faults.network[0].delay_ms=200' --set 'faults.network[0].jitter_ms=100' --out "$out/fault-bursty-links" --quiet
} > "$res/fault-slow-links.md"
cat "$res/fault-slow-links.md"
