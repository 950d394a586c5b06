#!/usr/bin/env bash
# The monitor's order and minimum distances over a lockstep run match the recorded run's metrics,
# and its --json output is valid JSON lines with the documented fields; --once prints one.
source "$(dirname "$0")/lib.sh"
isolate "$@"
MON=$ERC_BUILD/bin/erc-monitor
scenario=$SCEN/published-vshape.yaml
"$MON" --domain "$ERC_DOMAIN" --scenario "$scenario" --json --interval 0.2 --timeout 60 > "$WORK/mon.jsonl" &
mon=$!
sleep 1
# A lockstep run is over in a second: the start delay lets the monitor match every agent first.
"$LAUNCH" "$scenario" --domain "$ERC_DOMAIN" --set run.start_delay_s=2 --record "$WORK/run" --quiet > /dev/null || fail "run failed"
wait $mon || fail "monitor exited $?"
"$PY" - "$WORK/mon.jsonl" "$WORK/run/summary.json" <<'PYEOF' || fail "monitor and record disagree"
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert lines, "no JSON lines"
snaps = [json.loads(l) for l in lines]          # every line is one JSON object
documented = ["t", "step", "robots_alive", "robots_expected", "order_polarization", "order_pairwise",
              "min_robot_distance_m", "min_obstacle_clearance_m", "collisions", "modes", "robots"]
for s in snaps:
    missing = [k for k in documented if k not in s]
    assert not missing, "missing fields %s" % missing
    for r in s["robots"]:
        for k in ("id", "mode", "kappa", "leader", "speed", "age_ms", "rate_hz", "loss"):
            assert k in r, "robot field %s missing" % k
last = snaps[-1]
rec = json.load(open(sys.argv[2]))
print("monitor: %d lines, phase %s, steps complete %d of %d" % (len(snaps), last["phase"], last["steps_complete"], rec["steps"]))
print("order: monitor %.6f, record %.6f" % (last["order_polarization_run"], rec["order_polarization"]))
print("min robot distance: monitor %.6f, record %.6f" % (last["run_min_robot_distance_m"], rec["min_robot_distance_m"]))
print("min clearance: monitor %.6f, record %.6f" % (last["run_min_obstacle_clearance_m"], rec["min_obstacle_clearance_m"]))
assert last["phase"] == "ended" and last["outcome"] == rec["outcome"], "end of run not seen"
assert last["robots_expected"] == 5 and last["modes"]["formation"] + last["modes"]["tailgating"] <= 5
assert last["steps_complete"] >= 0.95 * rec["steps"], "monitor saw too few steps"
assert abs(last["order_polarization_run"] - rec["order_polarization"]) < 2e-3
assert abs(last["run_min_robot_distance_m"] - rec["min_robot_distance_m"]) < 1e-5
assert abs(last["run_min_obstacle_clearance_m"] - rec["min_obstacle_clearance_m"]) < 1e-5
PYEOF
# --once on a running swarm: one line, then exit 0; on an empty domain: exit 1.
"$LAUNCH" "$SCEN/forest-pentagon.yaml" --clock realtime --domain "$ERC_DOMAIN" --quiet > /dev/null 2>&1 &
launcher=$!
"$MON" --domain "$ERC_DOMAIN" --once --timeout 20 > "$WORK/once.json" || fail "--once exited $?"
kill -INT $launcher; wait $launcher || true
[ "$(wc -l < "$WORK/once.json")" -eq 1 ] || fail "--once printed $(wc -l < "$WORK/once.json") lines"
"$PY" -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["robots_alive"] == 5, s["robots_alive"]' "$WORK/once.json" || fail "--once snapshot"
set +e
"$MON" --domain "$((ERC_DOMAIN + 50))" --once --timeout 2 > /dev/null 2>&1; rc=$?
set -e
[ $rc -eq 1 ] || fail "--once on an empty domain exited $rc, expected 1"
assert_no_leftovers
echo PASS
