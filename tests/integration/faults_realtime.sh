#!/usr/bin/env bash
# Network faults on real packets: a realtime run (time scale 2) of the safe pentagon with 20 %
# loss and 100 +- 20 ms delay on every robot-robot link completes without contact, and the
# summary's per-link counts (the messages of the swarm, counted by each receiver's fault transport)
# show about 20 % of the robots' states dropped and none of the world's messages.
source "$(dirname "$0")/lib.sh"
isolate "$@"
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/faulted.yaml" <<'YAML'
faults:
  seed: 9
  network:
    - {from: [0, 1, 2, 3, 4], to: [0, 1, 2, 3, 4], loss: 0.2, delay_ms: 100, jitter_ms: 20}
YAML
rc=$(status_of "$WORK/launch.out" "$LAUNCH" "$WORK/faulted.yaml" --set run.clock=realtime --set run.time_scale=2 \
  --domain "$ERC_DOMAIN" --record "$WORK/run" --quiet)
[ "$rc" -eq 0 ] || fail "the faulted realtime run exited $rc"
"$PY" - "$WORK/run/summary.json" <<'PY' || fail "summary check"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["outcome"] == "success" and not s["collisions"], (s["outcome"], s["collisions"])
robot = [l for l in s["links"] if l["from"] != "world" and l["to"] != "world"]
world = [l for l in s["links"] if l["from"] == "world" or l["to"] == "world"]
assert len(robot) == 20, f"{len(robot)} robot-robot links"
sent = sum(l["sent"] for l in robot)
share = sum(l["dropped"] for l in robot) / sent
sd = (0.2 * 0.8 / sent) ** 0.5
assert abs(share - 0.2) < 4 * sd, f"robot-robot loss {share:.4f} of {sent} states"
assert all(l["delayed"] == l["delivered"] for l in robot), "a delivered robot-robot state was not delayed"
assert world and all(l["dropped"] == 0 and l["delayed"] == 0 for l in world), "the world's links are not faulted"
print(f"{sent} robot-robot states, {share:.3f} dropped; {sum(l['sent'] for l in world)} world messages untouched")
PY
assert_no_leftovers
echo PASS
