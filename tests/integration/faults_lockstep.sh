#!/usr/bin/env bash
# Network faults in simulated time: a lockstep multi-process run under 20 % loss, 100 +- 20 ms
# delay on the robots' links and a 10 s partition gives the same recording and the same per-link
# counts as the in-process runner, about 20 % of what the robots sent is dropped outside the
# partition, and every fault event is in faults.csv and the summary. Then the same with faults on
# the world's links too (odometry and scans late, lost and overtaken, commands late): the two
# runners still agree to the byte, contacts included. Whether a late loop touches anything is
# the fault sweep's to measure, not this run's: with these faults the safe preset touches in 16
# of 20 fault seeds (17 of 20 before the speed cap's fallback changed); seed 3 was one of the
# three that did not, until the change made it one that does (docs/faults.md, not safe yet).
source "$(dirname "$0")/lib.sh"
isolate "$@"
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/faulted.yaml" <<'YAML'
faults:
  seed: 5
  network:
    - {from: robots, to: robots, loss: 0.2, delay_ms: 100, jitter_ms: 20}
  partitions:
    - {groups: [[0, 1], [2, 3, 4]], at_s: 14, until_s: 24}
YAML
rc=$(status_of "$WORK/launch.out" "$LAUNCH" "$WORK/faulted.yaml" --domain "$ERC_DOMAIN" --record "$WORK/lockstep" --quiet)
[ "$rc" -eq 0 ] || fail "the faulted lockstep run exited $rc"
"$SIM" "$WORK/faulted.yaml" --record "$WORK/sim" --quiet || fail "erc-sim exited $?"
for f in steps.csv metrics.csv faults.csv; do
  cmp "$WORK/lockstep/$f" "$WORK/sim/$f" || fail "$f differs between lockstep and in-process"
done
"$PY" - "$WORK/lockstep/summary.json" "$WORK/sim/summary.json" <<'PY' || fail "summary check"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["outcome"] == "success", a["outcome"]
assert a["links"] == b["links"], "per-link counts differ between lockstep and in-process"
robots = [l for l in a["links"] if l["from"] != "world" and l["to"] != "world"]
world = [l for l in a["links"] if l not in robots]
assert len(robots) == 20, len(robots)  # 5 robots, every ordered pair
assert len(world) == 10 and all(l["delivered"] == l["sent"] for l in world), world  # no rule names them
a["links"] = robots
sent = sum(l["sent"] for l in a["links"])
dropped = sum(l["dropped"] - l["partitioned"] for l in a["links"])
cut = sum(l["partitioned"] for l in a["links"])
assert all(l["delayed"] == l["delivered"] for l in a["links"]), "every delivered state is delayed"
# Loss applies to what the partition lets through: 20 % of it, within 4 standard deviations.
passed = sent - cut
share = dropped / passed
sd = (0.2 * 0.8 / passed) ** 0.5
assert abs(share - 0.2) < 4 * sd, f"loss share {share:.4f}"
assert cut > 0, "the partition cut nothing"
whats = [e["what"] for e in a["faults"]]
assert any("partition 0 starts" in w for w in whats) and any("partition 0 heals" in w for w in whats), whats
print(f"{sent} states sent, {share:.3f} of those the partition let through lost, {cut} cut by the partition")
PY

# The world's links faulted too: every link of the run passes the same model in both runners.
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/world.yaml" <<'YAML'
faults:
  seed: 3
  network:
    - {from: "*", to: "*", loss: 0.1, delay_ms: 60, jitter_ms: 40}
YAML
rc=$(status_of "$WORK/launch-world.out" "$LAUNCH" "$WORK/world.yaml" --set time.limit_s=25 --domain "$ERC_DOMAIN" --record "$WORK/lockstep-world" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the lockstep run with the world's links faulted exited $rc"
"$SIM" "$WORK/world.yaml" --set time.limit_s=25 --record "$WORK/sim-world" --quiet || [ $? -eq 1 ] || fail "erc-sim exited with the world's links faulted"
for f in steps.csv metrics.csv faults.csv; do
  cmp "$WORK/lockstep-world/$f" "$WORK/sim-world/$f" || fail "$f differs between lockstep and in-process (world links faulted)"
done
"$PY" - "$WORK/lockstep-world/summary.json" "$WORK/sim-world/summary.json" <<'PY' || fail "summary check (world links faulted)"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["links"] == b["links"], "per-link counts differ between lockstep and in-process"
assert len(a["links"]) == 30, len(a["links"])  # 20 robot links, 5 from the world, 5 to it
for end in ("from", "to"):
    w = [l for l in a["links"] if l[end] == "world"]
    assert len(w) == 5 and all(l["dropped"] > 0 and l.get("overtaken", 0) > 0 for l in w), w
    assert all(l["delivered"] + l["dropped"] + l["overtaken"] == l["sent"] for l in w), w
assert a["collisions"] == b["collisions"], (a["collisions"], b["collisions"])
print(f"world links faulted: {a['outcome']}, {len(a['collisions'])} contacts in both runners, smallest distance {a['min_robot_distance_m']:.3f} m")
PY
assert_no_leftovers
echo PASS
