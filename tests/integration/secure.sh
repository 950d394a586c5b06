#!/usr/bin/env bash
# A secure swarm (deploy/security/make-certs.sh, erc-launch --secure) runs the paper's scenario
# paced, while an outsider without a certificate listens and writes on its domain, an insider
# with robot 2's certificate sends 2,000 forged and broken states and commands about robot 3, and
# a monitor with the monitor's certificate watches. The outsider (and a second one with a
# certificate for robot 2 from a CA of its own) discovers no topic, reads nothing and gets
# nothing in; robot 3's peers refuse every sample the insider sends about it (the
# sender is the participant authenticated as robot 2); the recording is the plain in-process
# run's, byte for byte.
source "$(dirname "$0")/lib.sh"
isolate "$@"
ROGUE=$ERC_BUILD/bin/erc-rogue
scenario=$SCEN/safe-pentagon.yaml
certs=$WORK/certs
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$scenario" "$certs" > "$WORK/certs.out" ||
  fail "make-certs.sh failed"
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$scenario" "$WORK/foreign-ca" > /dev/null ||
  fail "make-certs.sh failed (a second CA)"
"$SIM" "$scenario" --record "$WORK/plain" --quiet > /dev/null || fail "the plain run failed"

"$LAUNCH" "$scenario" --secure "$certs" --domain "$ERC_DOMAIN" --set run.lockstep_pace=2 --record "$WORK/secure" \
  --summary "$WORK/summary.json" --quiet > "$WORK/launch.out" 2>&1 &
launch=$!
"$ERC_BUILD/bin/erc-monitor" --domain "$ERC_DOMAIN" --scenario "$scenario" --secure "$certs" --json --interval 0.5 \
  --timeout 30 > "$WORK/monitor.jsonl" 2> "$WORK/monitor.err" &
monitor=$!
# The outsider listens for 8 s, from the swarm's start-up into its run.
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --listen 8 > "$WORK/outsider.json" 2> "$WORK/outsider.err" &
outsider=$!
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --secure "$WORK/foreign-ca" --member robot_2 --listen 8 \
  > "$WORK/forger.json" 2> "$WORK/forger.err" &
forger=$!
# Paced: the agents' state readers keep one sample per robot (depth 1, best effort), so a burst
# loses samples before a busy listener takes them, and the counts below would not be exact.
"$ROGUE" --domain "$ERC_DOMAIN" --scenario "$scenario" --secure "$certs" --member robot_2 --about 3 --samples 2000 --pace-ms 4 \
  > "$WORK/insider.json" 2> "$WORK/insider.err" || {
  cat "$WORK/insider.err" >&2
  fail "the insider with robot 2's certificate failed"
}
wait $outsider || { cat "$WORK/outsider.err" >&2; fail "the outsider failed"; }
wait $forger || { cat "$WORK/forger.err" >&2; fail "the outsider with a foreign CA failed"; }
kill -0 $launch 2> /dev/null || fail "the run ended before the insider was done: the counts would be short"
rc=0
wait $launch || rc=$?
cat "$WORK/launch.out" >&2
[ $rc -eq 0 ] || fail "the secure run exited with $rc"
wait $monitor || { cat "$WORK/monitor.err" >&2; fail "the monitor exited badly"; }
grep -q "killed by signal\|Assertion\|Aborted" "$WORK/launch.out" && fail "a process crashed"
cmp "$WORK/plain/steps.csv" "$WORK/secure/steps.csv" || fail "the secure run's trajectory differs from the plain one"
cmp "$WORK/plain/metrics.csv" "$WORK/secure/metrics.csv" || fail "the secure run's metrics differ from the plain one"
"$PY" - "$WORK/summary.json" "$WORK/outsider.json" "$WORK/insider.json" "$WORK/monitor.jsonl" "$WORK/forger.json" <<'PYEOF'
import json, sys
summary = json.load(open(sys.argv[1]))
outsider, insider = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
forger = json.load(open(sys.argv[5]))
assert summary["outcome"] == "success" and not summary["collisions"], (summary["outcome"], summary["collisions"])
# The outsider saw that participants exist (their announcements are plain, as DDS Security has
# them), and nothing else: no topic, no sample; its samples reached no one.
assert outsider["participants"] >= 1, outsider
assert outsider["publications"] == 0 and outsider["subscriptions"] == 0 and outsider["topics"] == [], outsider
assert outsider["read"] == 0 and outsider["written"] > 0, outsider
# A certificate of another CA authenticates no one: the same.
assert forger["publications"] == 0 and forger["subscriptions"] == 0 and forger["topics"] == [], forger
assert forger["read"] == 0 and forger["written"] > 0, forger
senders = {r["sender"] for r in summary["rejected"]}
assert senders == {"robot 2"}, senders
counts = {}
for r in summary["rejected"]:
    counts.setdefault(r["receiver"], {})[r["reason"]] = r["count"]
assert insider["sender"] == "robot 2" and insider["sent"] == 2000, insider
t, k = insider["by_topic"], insider["by_kind"]
for robot in range(5):
    got = counts.get(robot, {})
    # Every state reached every robot and was refused; the plausible ones about robot 3 (a
    # replay, a new incarnation, a future stamp, a few steps ahead) for their sender.
    assert sum(got.values()) == t["state"], (robot, got, t)
    assert got["wrong_sender"] == k["replay"] + k["other_incarnation"] + k["future_stamp"] + k["ahead_step"], got
    assert got["non_finite"] == k["nan"] + k["infinity"], got
assert counts["world"] == {"non_finite": k["command_nan"], "future_step": k["command_future_step"],
                           "wrong_sender": k["command"]}, counts["world"]
# The monitor (its own certificate) saw the swarm and the refusals.
lines = [json.loads(l) for l in open(sys.argv[4]) if l.strip()]
assert max(len(l["robots"]) for l in lines) == 5, "the secure monitor did not see every robot"
assert max(l["refused"] for l in lines) > 0, "the secure monitor saw no refusal"
print("outsider: %d participants seen, no topic, nothing read, %d samples written into nothing; insider: %d samples, "
      "all refused at every receiver" % (outsider["participants"], outsider["written"], insider["sent"]))
PYEOF
assert_no_leftovers
echo PASS
