#!/usr/bin/env bash
# Lockstep: kill -9 of one agent mid-run; the world waits for its command once, for
# run.agent_timeout_s (1 s here), declares the robot lost and goes on braking it, without the
# other agents waiting for it either. The same agent started again (a new process, a new
# incarnation, the same robot id, its wall clock 10 s behind) takes its robot over: the world waits for it again, the summary
# says it rejoined, and the run succeeds only once that robot is past the goal too. The plot reads
# the recording with its braking rows. Nothing is left running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
agent=
trap 'if [ -n "$agent" ]; then kill "$agent" 2> /dev/null || true; fi; rm -rf "$WORK"' EXIT
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --pace 8 --set run.agent_timeout_s=1 --domain "$ERC_DOMAIN" \
  --record "$WORK/rec" > "$WORK/out" 2>&1 &
launcher=$!
# Once the run is under way (the world's first progress line; a kill before the agent is matched
# is a start-up failure instead, as it was once on a loaded machine), a few simulated seconds more.
wait_for_run_start
sleep 0.3
line=$(pgrep -af "erc-agent .* --id 2 --domain $ERC_DOMAIN( |\$)") || fail "agent 2 not running"
kill -9 "${line%% *}"
for _ in $(seq 100); do grep -q "robot 2 lost at" "$WORK/out" && break; sleep 0.05; done
grep -q "robot 2 lost at" "$WORK/out" || { cat "$WORK/out"; fail "the world did not declare robot 2 lost"; }
sleep 0.5
# The launcher's own command line for that agent, run again, on a clock 10 s behind the
# others': its peers must take the new incarnation by its steps, not by its stamps.
${line#* } --clock-offset-s -10 > "$WORK/agent2" 2>&1 &
agent=$!
set +e
wait $launcher
rc=$?
wait $agent
agent_rc=$?
set -e
agent=
cat "$WORK/out" "$WORK/agent2"
[ $rc -eq 0 ] || fail "exit code $rc, expected 0"
[ $agent_rc -eq 0 ] || fail "the restarted agent exited $agent_rc, expected 0"
[ "$(json "$WORK/rec/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/rec/summary.json" outcome)"
[ "$(json "$WORK/rec/summary.json" lost_robots)" = "[2]" ] || fail "lost robots $(json "$WORK/rec/summary.json" lost_robots)"
grep -q "robot 2 rejoined at" "$WORK/out" || fail "the world did not say robot 2 rejoined"
# Every peer takes the new incarnation by the step the world takes its command (2 steps of slack),
# though its stamps are 10 s behind the old incarnation's (ordered by stamps, the peers waited for
# the new stamps to pass the old ones: 17 steps, each stalled by the peers' timeout).
"$PY" - "$WORK/out" <<'PYEOF' || fail "the peers did not take robot 2's new incarnation at once"
import re, sys
out = open(sys.argv[1]).read()
rejoin = float(re.search(r"erc-world: robot 2 rejoined at t=([\d.]+) s", out).group(1)) / 0.05
taken = {int(a): int(s) for a, s in re.findall(r"erc-agent (\d): peer 2 restarted: a new incarnation from step (\d+)", out)}
assert sorted(taken) == [0, 1, 3, 4], taken
assert all(s - rejoin <= 2 for s in taken.values()), (rejoin, taken)
print(f"rejoin at step {rejoin:.0f}; peers took the new incarnation from steps {sorted(taken.values())}")
PYEOF
grep -q "robot 2, rejoined at t=" "$WORK/out" || fail "the result does not say robot 2 rejoined"
"$PY" - "$WORK/rec" <<'PYEOF' || fail "the recording does not show the loss and the rejoin"
import csv, json, sys, yaml
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
assert len(s["losses"]) == 1, s["losses"]
loss = s["losses"][0]
assert loss["robot"] == 2 and loss["rejoined"] and loss["rejoined_step"] > loss["step"], loss
rows = [r for r in csv.DictReader(open(run + "/steps.csv")) if r["robot"] == "2"]
braking = [int(r["step"]) for r in rows if r["mode"] == "braking"]
lost_from, back_at = loss["step"] + 1, loss["rejoined_step"]
# Braked from the loss to the rejoin (the rejoin's own step too when that command was stale),
# driven by its agent before and after; and it reached the goal.
assert set(range(lost_from, back_at + 1)) <= set(braking) <= set(range(lost_from, back_at + 2)), (lost_from, back_at, braking[:3], braking[-3:])
# Meanwhile (1.5 s or more of wall time, paced at 8 simulated seconds per wall second) the run went
# on without it: had the others waited for its state at every step (half the agent timeout), a
# few steps at most.
assert back_at - loss["step"] > 60, f"only {back_at - loss['step']} steps while robot 2 was lost"
goal = yaml.safe_load(open(run + "/scenario.yaml"))["goal"]["x"]
assert float(rows[-1]["px"]) > goal, "robot 2 short of the goal"
# Paced at 8 simulated seconds per wall second, the run takes about 6 s plus the one wait; waiting
# for the lost robot at every step (the world, or the agents for its state) would take minutes.
assert s["wall_time_s"] < 20, f"took {s['wall_time_s']:.1f} s"
print(f"robot 2 lost at {loss['t_s']:.2f} s, rejoined at {loss['rejoined_t_s']:.2f} s, past the goal at {s['travel_time_s']:.2f} s")
PYEOF
"$PY" "$ERC_TOP/tools/research/plot/erc_plot.py" "$WORK/rec" --only modes,paths --out "$WORK/fig" > /dev/null || fail "erc-plot could not read the recording"
[ -s "$WORK/fig/modes.png" ] || fail "no modes.png"
assert_no_leftovers
echo PASS
