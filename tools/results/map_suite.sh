#!/usr/bin/env bash
# The narrow-space map suite (issue: ERC that never stalls): 40 maps of each erc-mapgen family,
# seeds from 1 (200 maps, 3-12 robots), run in-process with a preset's base scenario; a table per
# family and per robot count (reached, stalled, contact, travel time, order) in
# tools/results/map-suite.md. The maps are drawn again each time (the same seeds give the same
# files), so only this script is kept. About 30 s on 2 cores.
# Usage: tools/results/map_suite.sh [BASE_SCENARIO] [MAPS_PER_FAMILY] [RUNS_DIR]   (build first)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
base=${1:-$top/deploy/scenarios/safe-pentagon.yaml}
count=${2:-40}
out=${3:-$top/runs/results/map-suite}
rm -rf "$out"
mkdir -p "$out/summaries"
"$build/tools/erc-mapgen" --out "$out/maps" --base "$base" --count "$count" --seed 1
# Two at a time: one per core.
find "$out/maps" -name '*.yaml' -print0 | sort -z |
  xargs -0 -P 2 -I{} sh -c '"$0" "$1" --summary "$2/summaries/$(basename "$1" .yaml).json" --quiet > /dev/null 2>&1; [ $? -le 1 ]' \
    "$build/tools/erc-sim" {} "$out"
/usr/bin/python3 - "$out" "$(basename "$base")" "$count" > "$top/tools/results/map-suite.md" <<'PYEOF'
import csv, json, statistics, sys
out, base, count = sys.argv[1], sys.argv[2], sys.argv[3]
maps = list(csv.DictReader(open(out + "/maps/maps.csv")))
rows = []
for m in maps:
    s = json.load(open("%s/summaries/%s.json" % (out, m["file"][:-5])))
    rows.append((m, s))
def table(title, key, keys):
    print("| %s | maps | reached | stalled (timeout) | contact | travel time (s), reached | order (pairwise), reached |" % title)
    print("|---|---|---|---|---|---|---|")
    for k in keys:
        group = [(m, s) for m, s in rows if key(m) == k]
        if not group:
            continue
        reached = [s for m, s in group if s["outcome"] == "success"]
        stalled = sum(1 for m, s in group if s["outcome"] == "timeout")
        contact = sum(1 for m, s in group if s["collisions"])
        tt = "%.1f" % statistics.mean(s["travel_time_s"] for s in reached) if reached else "-"
        order = "%.3f" % statistics.mean(s["order_pairwise"] for s in reached) if reached else "-"
        print("| %s | %d | %d | %d | %d | %s | %s |" % (k, len(group), len(reached), stalled, contact, tt, order))
    print()
print("Narrow-space map suite: %s maps per family from seed 1 (`erc-mapgen`), base `%s`, in-process "
      "(`tools/results/map_suite.sh`). A stall is a run that timed out (180 s) without contact.\n" % (count, base))
families = ["forest", "funnel", "angled", "chain", "forest_funnel"]
table("family", lambda m: m["family"], families)
total = len(rows)
print("All: %d maps, %d reached, %d stalled, %d with contact.\n" % (
    total, sum(1 for m, s in rows if s["outcome"] == "success"), sum(1 for m, s in rows if s["outcome"] == "timeout"),
    sum(1 for m, s in rows if s["collisions"])))
table("robots", lambda m: int(m["robots"]), range(1, 31))
PYEOF
cat "$top/tools/results/map-suite.md"
