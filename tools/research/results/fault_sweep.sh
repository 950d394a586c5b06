#!/usr/bin/env bash
# The safe preset under faults, in-process (the same model as a lockstep multi-process run, bit
# for bit), 100 trials per row:
#   fault-sweep.md       success and smallest robot-robot distance over loss x delay (jitter
#                        +-20 ms on every robot-robot link; the figure: erc_plot.py RUNS/fault-sweep)
#   fault-sweep-all-links.md, fault-sweep-all-links-neither.md: the same on every link, the
#                        world's too, with and without the late-loop settings
#   fault-partitions.md  10 s partitions starting at four points of the run, with and without
#                        remembering lost peers and sensing robots (and with neither:
#                        fault-partitions-neither.md)
#   fault-ablations.md   every fault-related safety addition removed alone, 20 % loss and 100 ms
#   fault-processes.md   robot 2's agent killed, restarted, paused
#   fault-isolated.md    robot 2 cut off from every peer for 10 s, with each safety addition
#                        removed alone and with both (fault-isolated-neither.md)
# About 4 minutes on 2 cores. Usage: tools/research/results/fault_sweep.sh [RUNS_DIR]   (build first)
source "$(dirname "$0")/lib.sh"
out=${1:-$top/runs/results}
exp=$bin/erc-experiment
shapes=("$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml")
mkdir -p "$out"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe --trials 100 --jitter 0.3 --inprocess \
  --set 'faults.network[0].from=robots' --set 'faults.network[0].to=robots' --set 'faults.network[0].jitter_ms=20' \
  --sweep 'faults.network[0].loss=0,0.1,0.2,0.3,0.5' --sweep 'faults.network[0].delay_ms=0,50,100,200,300' \
  --out "$out/fault-sweep" --quiet > "$res/fault-sweep.md"
# The same sweep on every link, the world's included (each robot's odometry, scan and commands
# late and lost, as for a controller off board over a radio): with the late-loop settings
# (safe-late-loop) and without them (safe).
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe-late-loop --trials 100 --jitter 0.3 --inprocess \
  --set 'faults.network[0].jitter_ms=20' \
  --sweep 'faults.network[0].loss=0,0.1,0.2,0.3,0.5' --sweep 'faults.network[0].delay_ms=0,50,100,200,300' \
  --out "$out/fault-sweep-all-links" --quiet > "$res/fault-sweep-all-links.md"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe --trials 100 --jitter 0.3 --inprocess \
  --set 'faults.network[0].jitter_ms=20' \
  --sweep 'faults.network[0].loss=0,0.1,0.2,0.3,0.5' --sweep 'faults.network[0].delay_ms=0,50,100,200,300' \
  --out "$out/fault-sweep-all-links-neither" --quiet > "$res/fault-sweep-all-links-neither.md"
partition() { echo "{groups: [[0, 1], [2, 3, 4]], at_s: $1, until_s: $(( $1 + 10 ))}"; }
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-no-remember-peers safe-no-sensed-robots --trials 100 \
  --jitter 0.3 --inprocess --sweep "faults.partitions[0]=$(partition 8),$(partition 12),$(partition 16),$(partition 20)" \
  --out "$out/fault-partitions" --quiet > "$res/fault-partitions.md"
# Neither remembering lost peers nor sensing robots: what the two additions cover for each other.
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe-no-remember-peers --trials 100 --jitter 0.3 --inprocess \
  --set controller.avoid_sensed_robots=false --sweep "faults.partitions[0]=$(partition 12)" \
  --out "$out/fault-partitions-neither" --quiet > "$res/fault-partitions-neither.md"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-no-extrapolation safe-no-remember-peers safe-no-sensed-robots \
  --trials 100 --jitter 0.3 --inprocess \
  --set 'faults.network[0].from=robots' --set 'faults.network[0].to=robots' \
  --set 'faults.network[0].loss=0.2' --set 'faults.network[0].delay_ms=100' --set 'faults.network[0].jitter_ms=20' \
  --out "$out/fault-ablations" --quiet > "$res/fault-ablations.md"
# Process faults on robot 2 mid-run (12 s, in the passage's approach): killed for good, killed
# and restarted 3 s later (a new controller, a new incarnation), paused for 2 s.
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe --trials 100 --jitter 0.3 --inprocess \
  --sweep 'faults.processes[0]={robot: 2, action: kill, at_s: 12},{robot: 2, action: restart, at_s: 12, for_s: 3},{robot: 2, action: pause, at_s: 12, for_s: 2}' \
  --out "$out/fault-processes" --quiet > "$res/fault-processes.md"
# Robot 2 alone in a partition from 12 s to 22 s: the fail-safes of a robot that hears no peer.
isolated='faults.partitions[0]={groups: [[2], [0, 1, 3, 4]], at_s: 12, until_s: 22}'  # the world unlisted: robot 2 keeps its odometry
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-no-remember-peers safe-no-sensed-robots \
  --trials 100 --jitter 0.3 --inprocess --sweep "$isolated" --out "$out/fault-isolated" --quiet > "$res/fault-isolated.md"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe-no-remember-peers --trials 100 --jitter 0.3 --inprocess \
  --set controller.avoid_sensed_robots=false --sweep "$isolated" \
  --out "$out/fault-isolated-neither" --quiet > "$res/fault-isolated-neither.md"
