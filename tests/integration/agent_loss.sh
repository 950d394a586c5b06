#!/usr/bin/env bash
# kill -9 of one agent mid-run (realtime, time scale 2): its robot brakes, and after
# run.agent_timeout_s (1 s here) without a command it is lost and stays where it stopped; the run
# goes on and ends on the other robots alone (success once they are past the goal, exit 0), with
# robot 2 reported lost and not back, its recorded rows braking from the loss on; nothing is left
# running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
goal=-4
before=$(cpu_ticks)
# Only the lost robot may brake, so the others' watchdogs hold a late command up to
# run.command_timeout_s (0.25 simulated s, 125 ms here) instead of braking once it is a step old
# (the scenario's choice): the hypervisor of a shared machine may stop this one for tens of ms
# (27 % steal once: robot 0 braked a step, its command two ticks old), which is not what this
# test is about (integration.realtime is).
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --clock realtime --time-scale 2 --set run.agent_timeout_s=1 --set run.stale_command=hold \
  --set goal.x=$goal --domain "$ERC_DOMAIN" --record "$WORK/rec" > "$WORK/out" 2>&1 &
launcher=$!
kill_agent_mid_run 2
finish_run $launcher "$before"
[ "$(json "$WORK/rec/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/rec/summary.json" outcome)"
[ "$(json "$WORK/rec/summary.json" lost_robots)" = "[2]" ] || fail "lost robots $(json "$WORK/rec/summary.json" lost_robots)"
grep -q "robot 2 lost at" "$WORK/out" || fail "the world did not say robot 2 was lost"
grep -q "t=[0-9.]* s  robot 2$" "$WORK/out" || fail "the result does not list robot 2 as lost"
"$PY" - "$WORK/rec" "$goal" <<'PYEOF' || fail "the recording does not show the loss"
import csv, json, sys
run, goal = sys.argv[1], float(sys.argv[2])
s = json.load(open(run + "/summary.json"))
assert len(s["losses"]) == 1, s["losses"]
loss = s["losses"][0]
assert loss["robot"] == 2 and not loss["rejoined"], loss
rows = {}
for r in csv.DictReader(open(run + "/steps.csv")):
    rows.setdefault(int(r["robot"]), []).append(r)
lost = rows[2][loss["step"] + 1:]
assert lost and all(r["mode"] == "braking" for r in lost), "robot 2 not braking after its loss"
assert all(float(r[c]) == 0.0 for c in ("vx", "vy", "vz") for r in lost[-5:]), "robot 2 not at rest"
assert float(lost[-1]["px"]) < goal, "robot 2 reached the goal: the run proves nothing"
for robot, rs in rows.items():
    if robot != 2:
        assert float(rs[-1]["px"]) > goal, f"robot {robot} short of the goal"
        assert not any(r["mode"] == "braking" for r in rs), f"robot {robot} braked"
print(f"robot 2 lost at {loss['t_s']:.2f} s, stopped at x {float(lost[-1]['px']):.2f}; "
      f"the others past x {goal} at {s['travel_time_s']:.2f} s")
PYEOF
assert_no_leftovers
echo PASS
