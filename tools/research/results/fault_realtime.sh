#!/usr/bin/env bash
# Network faults on real packets: 10 realtime runs (time scale 1) of each paper shape with the
# safe preset, 20 % loss and 100 +- 20 ms on every robot-robot link, as real processes over DDS,
# one run at a time (a realtime run needs the cores' time). Writes docs/results/fault-realtime.md
# and prints the share of robot-robot datagrams dropped. Then the same on every link, the
# world's included (docs/results/fault-realtime-all-links.md). About 35 minutes.
# Usage: tools/research/results/fault_realtime.sh [RUNS_DIR]   (build first; with ERC_BIN_DIR set, the
# programs are taken from there, e.g. a copy that a rebuild meanwhile does not change)
source "$(dirname "$0")/lib.sh"
experiment=$bin/erc-experiment
out=${1:-$top/runs/results}
robots='[0, 1, 2, 3, 4]'
"$experiment" --scenario "$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml" \
  --controller erc --preset safe --trials 10 --jitter 0.3 --jobs 1 --set run.clock=realtime \
  --set "faults.network[0].from=$robots" --set "faults.network[0].to=$robots" --set 'faults.network[0].loss=0.2' \
  --set 'faults.network[0].delay_ms=100' --set 'faults.network[0].jitter_ms=20' \
  --out "$out/fault-realtime" --quiet > "$res/fault-realtime.md"
"$experiment" --scenario "$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml" \
  --controller erc --preset safe --trials 10 --jitter 0.3 --jobs 1 --set run.clock=realtime \
  --set 'faults.network[0].loss=0.2' --set 'faults.network[0].delay_ms=100' --set 'faults.network[0].jitter_ms=20' \
  --out "$out/fault-realtime-all-links" --quiet > "$res/fault-realtime-all-links.md"
"$py" - "$out/fault-realtime/trials" <<'PY'
import glob, json, os, sys
sent = dropped = 0
for path in glob.glob(os.path.join(sys.argv[1], "*", "summary.json")):
    links = [l for l in json.load(open(path)).get("links", []) if "world" not in (l["from"], l["to"])]
    sent += sum(l["sent"] for l in links)
    dropped += sum(l["dropped"] for l in links)
print(f"robot-robot datagrams: {sent}, dropped {dropped / max(sent, 1):.4f}")
PY
