#!/usr/bin/env bash
# Process faults on real processes (realtime, time scale 1): robot 2's agent is killed with
# SIGKILL at t = 8 s and a new agent process starts 3 s later; robot 3's agent is stopped with
# SIGSTOP at t = 16 s for 2 s. The run completes without contact; the world sees robot 2's new
# incarnation; every peer and the monitor flag robot 3 stale within 0.5 s of its stop and hear it
# again once it resumes; nothing is left running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/faulted.yaml" <<'YAML'
faults:
  processes:
    - {robot: 2, action: restart, at_s: 8, for_s: 3}
    - {robot: 3, action: pause, at_s: 16, for_s: 2}
YAML
shm_before=$(ls /dev/shm | sort)
"$ERC_BUILD/bin/erc-monitor" --domain "$ERC_DOMAIN" --scenario "$WORK/faulted.yaml" --json --interval 0.05 \
  --timeout 30 > "$WORK/monitor.jsonl" 2> "$WORK/monitor.err" &
monitor=$!
rc=$(status_of "$WORK/launch.out" "$LAUNCH" "$WORK/faulted.yaml" --set run.clock=realtime --set run.time_scale=1 \
  --domain "$ERC_DOMAIN" --record "$WORK/run" --quiet)
wait $monitor || fail "the monitor exited $?"
[ "$rc" -eq 0 ] || fail "the run exited $rc"
assert_no_leftovers
shm_after=$(ls /dev/shm | sort)
[ "$shm_before" = "$shm_after" ] || fail "/dev/shm changed: $(comm -13 <(echo "$shm_before") <(echo "$shm_after"))"
"$PY" - "$WORK/run/summary.json" "$WORK/launch.out" "$WORK/monitor.jsonl" <<'PY' || fail "fault check"
import json, re, sys
s = json.load(open(sys.argv[1]))
out = open(sys.argv[2]).read()
assert s["outcome"] == "success" and not s["collisions"], (s["outcome"], s["collisions"])
assert re.search(r"erc-world: robot 2 has a new agent at t = ", out), "no new incarnation of robot 2"
assert any("robot 2 has a new agent" in e["what"] for e in s["faults"]), s["faults"]
assert "erc-agent 2 killed by signal 9" in out, "agent 2 was not killed"
# Every peer of robot 3 flags it stale within 0.5 s of its stop at 16 s and hears it again.
stale = {int(m.group(1)): float(m.group(2)) for m in re.finditer(r"erc-agent (\d): peer 3 stale at t = ([\d.]+) s", out)}
again = {int(m.group(1)): float(m.group(2)) for m in re.finditer(r"erc-agent (\d): peer 3 heard again at t = ([\d.]+) s", out)}
assert sorted(stale) == [0, 1, 2, 4], f"peers that flagged robot 3 stale: {sorted(stale)}"
assert all(16.0 < t <= 16.5 for t in stale.values()), f"stale at {stale}"
assert sorted(again) == [0, 1, 2, 4] and all(t >= 18.0 for t in again.values()), f"heard again at {again}"
# The monitor: robot 3 stale within 0.5 s (simulated time of its snapshots) and back.
events = [e for line in open(sys.argv[3]) for e in json.loads(line).get("events", [])]
flagged = [e["t"] for e in events if e["text"].startswith("robot 3 stale")]
assert flagged and 16.0 < flagged[0] <= 16.5, f"monitor: robot 3 stale at {flagged}"
assert any(e["text"].startswith("robot 3 back") or "robot 3 is back" in e["text"] for e in events), "monitor: robot 3 not back"
print(f"peers flagged robot 3 stale at {sorted(stale.values())}, the monitor at {flagged[0]}; heard again at {sorted(again.values())}")
PY
