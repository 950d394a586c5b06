#!/usr/bin/env bash
# A realtime run completes with the outcome and travel time of the lockstep run within a few
# percent: on the forest pentagon (a success) at --time-scale 4, and on the paper's pentagon (where
# the paper's ERC reaches contact) at --time-scale 1. The paper's run is chaotic: a handful of
# commands that miss their tick on two cores bring the contact forward from 27.75 s to 18.3 s.
# At 4 (12.5 ms a tick) that happened in 1 of 11 runs here; at 2 (25 ms) in 2 of 3 full suite
# runs on a day the machine's CPU steal was 3-14 % (and in none of 7 runs alone at 0-1 %); at 1
# every tick has 50 ms.
source "$(dirname "$0")/lib.sh"
isolate "$@"
for run in forest-pentagon:4 paper-pentagon:1; do
  name=${run%%:*} scale=${run##*:}
  scenario=$SCEN/$name.yaml
  "$LAUNCH" "$scenario" --domain "$ERC_DOMAIN" --summary "$WORK/lock.json" --quiet > /dev/null || true
  before=$(cpu_ticks)
  "$LAUNCH" "$scenario" --domain "$ERC_DOMAIN" --clock realtime --time-scale "$scale" --summary "$WORK/rt.json" --quiet > "$WORK/out" 2>&1 || true
  cat "$WORK/out"
  echo "$name: CPU steal during the realtime run $(steal_percent "$before" "$(cpu_ticks)") %"
  lo=$(json "$WORK/lock.json" outcome); ro=$(json "$WORK/rt.json" outcome)
  [ "$lo" = "$ro" ] || fail "$name outcome: lockstep $lo, realtime $ro"
  "$PY" - "$WORK/lock.json" "$WORK/rt.json" "$name" <<'PYEOF' || fail "$name: travel time differs"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
rel = abs(b["travel_time_s"] - a["travel_time_s"]) / a["travel_time_s"]
print("%s: %s; travel time: lockstep %.2f s, realtime %.2f s (%.1f %%)" % (sys.argv[3], a["outcome"], a["travel_time_s"], b["travel_time_s"], 100 * rel))
sys.exit(0 if rel <= 0.05 else 1)
PYEOF
done
assert_no_leftovers
echo PASS
