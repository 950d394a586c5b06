#!/usr/bin/env bash
# erc-monitor --replay: a recorded run with network faults played back with --json at 50 times
# the recorded speed gives the recording's fault events at their times and its outcome; a
# missing directory or a malformed file is bad input (exit 2) naming the file and line.
source "$(dirname "$0")/lib.sh"
MON=$ERC_BUILD/bin/erc-monitor
run=$WORK/run
"$SIM" "$SCEN/safe-pentagon.yaml" --record "$run" --set faults.network[0].loss=0.2 \
  --set 'faults.partitions[0].groups=[[0,1],[2,3,4]]' --set faults.partitions[0].at_s=3 \
  --set faults.partitions[0].until_s=8 > /dev/null || fail "recording failed"
[ -f "$run/faults.csv" ] || fail "the recording has no faults.csv"
start=$(date +%s.%N)
"$MON" --replay "$run" --json --speed 50 --interval 0.02 > "$WORK/replay.jsonl" || fail "replay exited $?"
end=$(date +%s.%N)
"$PY" - "$WORK/replay.jsonl" "$run" "$start" "$end" <<'PYEOF' || fail "replay and recording disagree"
import csv, json, sys
lines = [json.loads(l) for l in open(sys.argv[1]).read().splitlines()]
rec = json.load(open(sys.argv[2] + "/summary.json"))
faults = [(float(r["t_s"]), r["what"]) for r in csv.DictReader(open(sys.argv[2] + "/faults.csv"))]
events = [e for l in lines for e in l["events"]]
numbers = [e["n"] for e in events]
assert numbers == sorted(set(numbers)), "events repeated or out of order across lines"
texts = [e["text"] for e in events]
seen = [(e["t"], e["text"]) for e in events if any(e["text"] == w for _, w in faults)]
print("fault events: recorded %s, replayed %s" % (faults, seen))
assert seen == faults, "fault events differ"
last = lines[-1]
print("end: replay %s/%s at t %.2f, record %s after %d steps" % (last["phase"], last["outcome"], last["t"], rec["outcome"], rec["steps"]))
assert last["phase"] == "ended" and last["outcome"] == rec["outcome"]
assert texts[-1] == "end of run: " + rec["outcome"], texts[-1]
assert last["step"] == rec["steps"] and last["collisions"] == len(rec["collisions"])
assert abs(last["run_min_robot_distance_m"] - rec["min_robot_distance_m"]) < 1e-5
assert abs(last["order_polarization_run"] - rec["order_polarization"]) < 1e-5
# Open faults by sim time: the partition only inside [3, 8).
for l in lines:
    part = any(f.startswith("partition") for f in l["faults_active"])
    assert part == (3 <= l["t"] < 8), "partition shown open=%s at t %.2f" % (part, l["t"])
assert any(3 <= l["t"] < 8 for l in lines), "no line inside the partition"
assert "loss 0.2 * -> *" in last["faults_active"]
# The run's per-link totals at the end.
links = {(l["from"], l["to"]): l for l in last["links"]}
for s in rec["links"]:
    l = links[(s["from"], s["to"])]
    assert (l["sent"], l["delivered"], l["dropped"]) == (s["sent"], s["delivered"], s["dropped"]), (l, s)
# 50 times the recorded speed: not faster than that.
wall = float(sys.argv[4]) - float(sys.argv[3])
print("replayed %.2f s of run in %.2f s" % (last["t"], wall))
assert wall >= last["t"] / 50 * 0.95, "replay ran faster than --speed"
PYEOF
# Bad input: exit 2 and a message that names what is wrong.
rc=$(status_of "$WORK/missing.out" "$MON" --replay "$WORK/nothing-here" --json)
[ "$rc" -eq 2 ] || fail "a missing directory exited $rc"
grep -q "nothing-here: expected a run directory" "$WORK/missing.out" || fail "no message for a missing directory"
sed -i '5s/formation/flying/; 5s/tailgating/flying/' "$run/steps.csv"
rc=$(status_of "$WORK/bad.out" "$MON" --replay "$run" --json)
[ "$rc" -eq 2 ] || fail "a malformed steps.csv exited $rc"
grep -q "steps.csv:5: mode: expected formation, tailgating, none or braking, found \"flying\"" "$WORK/bad.out" ||
  fail "no file:line message for a malformed steps.csv"
echo PASS
