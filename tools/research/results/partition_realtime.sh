#!/usr/bin/env bash
# A 10 s partition on real packets: 10 realtime runs (time scale 1) of each paper shape with the
# safe preset, the swarm cut into {0, 1} and {2, 3, 4} from t = 12 s (in the passage) to 22 s,
# the same jittered starts as the in-process trials (erc-experiment writes them). For each run:
# the outcome, the smallest distance, and how long after the heal the last of the twelve cut links (directed)
# was heard again (from the agents' "peer N heard again" lines). One run at a time. Writes
# docs/results/partition-realtime.md. About 15 minutes.
# Usage: tools/research/results/partition_realtime.sh [RUNS_DIR]   (build first; ERC_BIN_DIR as in
# process_realtime.sh)
source "$(dirname "$0")/lib.sh"
experiment=$bin/erc-experiment
launch=$bin/erc-launch
out=${1:-$top/runs/results}/partition-realtime
rm -rf "$out"
"$experiment" --scenario "$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml" \
  --controller erc --preset safe --trials 10 --jitter 0.3 --inprocess \
  --set 'faults.partitions[0]={groups: [[0, 1], [2, 3, 4]], at_s: 12, until_s: 22}' \
  --out "$out/plan" --quiet > /dev/null
for trial in "$out"/plan/trials/*/; do
  name=$(basename "$trial")
  mkdir -p "$out/runs/$name"
  "$launch" "$trial/scenario.yaml" --clock realtime --domain 91 --summary "$out/runs/$name/summary.json" --quiet \
    > "$out/runs/$name/log" 2>&1 || true
  echo "$name: $(grep -o 'outcome *[a-z_]*' "$out/runs/$name/log" | head -1)" >&2
done
"$py" - "$out/runs" > "$res/partition-realtime.md" <<'PY'
import json, os, re, sys
runs = sys.argv[1]
groups = {0: 0, 1: 0, 2: 1, 3: 1, 4: 1}
cross = {(a, b) for a in groups for b in groups if groups[a] != groups[b]}
print("| Run | Outcome | Min robot distance (m) | Last cut link heard again after the heal (s) |")
print("|---|---|---|---|")
worst, ok = 0.0, 0
names = sorted(os.listdir(runs))
for name in names:
    log = open(os.path.join(runs, name, "log")).read()
    try:
        s = json.load(open(os.path.join(runs, name, "summary.json")))
    except FileNotFoundError:
        print(f"| {name} | no summary | | |")
        continue
    again = {}
    for a, p, t in re.findall(r"erc-agent (\d): peer (\d) heard again at t = ([\d.]+) s", log):
        if float(t) >= 22.0:
            again.setdefault((int(p), int(a)), float(t))
    heard = [again[k] - 22.0 for k in cross if k in again]
    last = f"{max(heard):.2f}" if len(heard) == len(cross) else f"{len(cross) - len(heard)} of 12 links never"
    if len(heard) == len(cross):
        worst = max(worst, max(heard))
    ok += s["outcome"] == "success" and not s["collisions"]
    print(f"| {name} | {s['outcome']} | {s['min_robot_distance_m']:.3f} | {last} |")
print(f"\n{ok} of {len(names)} runs succeeded without contact; the slowest cut link was heard again {worst:.2f} s after the heal.")
PY
cat "$res/partition-realtime.md"
