#!/usr/bin/env bash
# kill -9 of one agent mid-run in lockstep: every other robot waits for robot 2's state in every
# step, gives up on it at half the agent timeout (1 s here) and commands without it, so that the
# world loses robot 2 alone, after the agent timeout of 2 s without its command, and the others
# go on (safe-pentagon: past a robot braked in their way). An agent whose lockstep is driven by
# its DDS listeners must still keep that time.
source "$(dirname "$0")/lib.sh"
isolate "$@"
before=$(cpu_ticks)
# Paced to about 10 s of wall time, so that the kill comes mid-run.
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --set run.lockstep_pace=4 --set run.agent_timeout_s=2 \
  --domain "$ERC_DOMAIN" --record "$WORK/rec" > "$WORK/out" 2>&1 &
launcher=$!
kill_agent_mid_run 2
finish_run $launcher "$before"
grep -q "robot 2 lost at" "$WORK/out" || fail "the world did not say robot 2 was lost"
grep "lost at" "$WORK/out" | grep -v "robot 2 lost at" && fail "the world lost a robot that waited for robot 2"
"$PY" - "$WORK/rec" <<'PYEOF' || fail "the recording does not show the loss of robot 2 alone"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["outcome"] == "success", s["outcome"]
assert [l["robot"] for l in s["losses"]] == [2] and not s["losses"][0]["rejoined"], s["losses"]
print(f"robot 2 lost at {s['losses'][0]['t_s']:.2f} s, the run ended at {s['travel_time_s']:.2f} s")
PYEOF
assert_no_leftovers
echo PASS
