#!/usr/bin/env bash
# Two rogue participants attack a plain lockstep swarm while it runs: one with an identity of its
# own sends 10,000 forged and broken samples of every kind (states, commands, a world status,
# sensors with the body 1 m off or no obstacle), one with robot 2's identity sends 2,000 broken ones. Every receiver
# refuses and counts every one of them by reason (the world's summary has the counts), no process
# crashes, and the attacked run's recording is byte-identical to the unattacked one. A listener
# (erc-rogue --listen) discovers the swarm's topics and reads its samples, as anyone can on a
# plain domain (tests/integration/secure.sh: not on a secure one).
source "$(dirname "$0")/lib.sh"
isolate "$@"
ROGUE=$ERC_BUILD/bin/erc-rogue
scenario=$SCEN/safe-pentagon.yaml
"$SIM" "$scenario" --record "$WORK/plain" --quiet > /dev/null || fail "the unattacked run failed"
# Paced to about 19 s of wall time, so that both rogues are done before the run ends.
"$LAUNCH" "$scenario" --domain "$ERC_DOMAIN" --set run.lockstep_pace=2 --record "$WORK/attacked" \
  --summary "$WORK/summary.json" --quiet > "$WORK/launch.out" 2>&1 &
launch=$!
"$ERC_BUILD/bin/erc-monitor" --domain "$ERC_DOMAIN" --scenario "$scenario" --json --interval 0.5 --timeout 30 \
  > "$WORK/monitor.jsonl" 2> "$WORK/monitor.err" &
monitor=$!
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --listen 8 > "$WORK/listener.json" 2> "$WORK/listener.err" &
listener=$!
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --samples 10000 > "$WORK/foreign.json" 2> "$WORK/foreign.err" &
foreign=$!
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --samples 2000 --as-robot 2 > "$WORK/robot2.json" 2> "$WORK/robot2.err" || {
  cat "$WORK/robot2.err" >&2
  fail "the rogue with robot 2's identity failed"
}
wait $foreign || { cat "$WORK/foreign.err" >&2; fail "the foreign rogue failed"; }
wait $listener || { cat "$WORK/listener.err" >&2; fail "the listener failed"; }
kill -0 $launch 2> /dev/null || fail "the run ended before the rogues were done: the counts would be short"
rc=0
wait $launch || rc=$?
cat "$WORK/launch.out" >&2
[ $rc -eq 0 ] || fail "the attacked run exited with $rc"
wait $monitor || fail "the monitor exited badly"
grep -q "killed by signal\|Assertion\|Aborted" "$WORK/launch.out" && fail "a process crashed"
cmp "$WORK/plain/steps.csv" "$WORK/attacked/steps.csv" || fail "the attacked run's trajectory differs"
cmp "$WORK/plain/metrics.csv" "$WORK/attacked/metrics.csv" || fail "the attacked run's metrics differ"
"$PY" - "$WORK/summary.json" "$WORK/foreign.json" "$WORK/robot2.json" "$WORK/monitor.jsonl" "$WORK/listener.json" <<'PYEOF'
import json, sys
listener = json.load(open(sys.argv[5]))
for topic in ("erc/state", "erc/command", "erc/world_status", "erc/sensors/3"):
    assert topic in listener["topics"], (topic, listener)
assert listener["read"] > 0 and listener["publications"] > 0 and listener["subscriptions"] > 0, listener
summary = json.load(open(sys.argv[1]))
foreign, robot2 = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
assert summary["outcome"] == "success" and not summary["collisions"], (summary["outcome"], summary["collisions"])
counts = {}
for r in summary["rejected"]:
    counts.setdefault((r["sender"], r["receiver"]), {})[r["reason"]] = r["count"]
def of(sender, receiver):
    return counts.get((sender["sender"], receiver), {})
assert foreign["sent"] == 10000 and robot2["sent"] == 2000 and robot2["sender"] == "robot 2"
t, k = foreign["by_topic"], foreign["by_kind"]
# The world reads the commands: each refused for the first check it fails.
world = of(foreign, "world")
assert world == {"non_finite": k["command_nan"], "future_step": k["command_future_step"], "wrong_sender": k["command"]}, world
for robot in range(5):
    got = of(foreign, robot)
    # Each agent reads every state, the status and its own sensors.
    want_total = t["state"] + t["status"] + foreign["sensors"][str(robot)]
    assert sum(got.values()) == want_total, (robot, got, want_total)
    assert got["non_finite"] == k["nan"] + k["infinity"], got
    assert got["out_of_bounds"] == k["huge_position"] + k["huge_velocity"], got
    assert got["unknown_robot"] == k["unknown_id"], got
    assert got["future_step"] == k["far_future_step"], got
    # A plausible sample, or one only a few steps ahead, fails at its sender first.
    assert got["wrong_sender"] == (k["ahead_step"] + k["replay"] + k["other_incarnation"] + k["future_stamp"]
                                   + k["status_ended"] + foreign["sensors"][str(robot)]), got
    # The impersonator's broken states, robot 2's own agent included.
    assert sum(of(robot2, robot).values()) == robot2["by_topic"]["state"], (robot, of(robot2, robot))
assert sum(of(robot2, "world").values()) == robot2["by_topic"]["command"], of(robot2, "world")
total = sum(sum(v.values()) for v in counts.values())
# The monitor saw the refusals: as the world's and agents' reports say, and its own.
lines = [json.loads(l) for l in open(sys.argv[4]) if l.strip()]
events = [e["text"] for l in lines for e in l["events"]]
assert any(foreign["sender"] in e and "refused" in e for e in events), events[-5:]
assert max(l["refused"] for l in lines) > 0
foreign_total = sum(sum(v.values()) for (s, r), v in counts.items() if s == foreign["sender"])
print("the foreign rogue's 10000 samples reached their readers %d times, all refused, each for its reason; "
      "%d refused in all; the monitor showed up to %d" % (foreign_total, total, max(l["refused"] for l in lines)))
PYEOF
assert_no_leftovers
echo PASS
