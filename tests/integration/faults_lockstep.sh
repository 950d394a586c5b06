#!/usr/bin/env bash
# Network faults in simulated time: a lockstep multi-process run under 20 % loss, 100 +- 20 ms
# delay and a 10 s partition gives the same recording and the same per-link counts as the
# in-process runner, about 20 % of what the robots sent is dropped outside the partition, and
# every fault event is in faults.csv and the summary.
source "$(dirname "$0")/lib.sh"
isolate "$@"
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/faulted.yaml" <<'YAML'
faults:
  seed: 5
  network:
    - {from: "*", to: "*", loss: 0.2, delay_ms: 100, jitter_ms: 20}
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
assert len(a["links"]) == 20, len(a["links"])  # 5 robots, every ordered pair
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
assert_no_leftovers
echo PASS
