#!/usr/bin/env bash
# Live faults on real packets (realtime, time scale 1): erc-fault partitions a running swarm into
# [0, 1] | [2, 3, 4] at about t = 8 s and heals it 12 s later: longer than the participants'
# 10 s lease, so the groups have forgotten each other and must rediscover. The monitor's link
# matrix shows the cut links within 0.5 s of the change; while cut, the robots of each group flag
# the others stale; within 2 s of the heal every robot hears every other again; the run completes
# without contact and its summary records both changes and the partitioned datagrams.
source "$(dirname "$0")/lib.sh"
isolate "$@"
FAULT=$ERC_BUILD/bin/erc-fault
scenario=$SCEN/safe-pentagon.yaml
"$ERC_BUILD/bin/erc-monitor" --domain "$ERC_DOMAIN" --scenario "$scenario" --json --interval 0.05 --timeout 30 \
  > "$WORK/monitor.jsonl" 2> "$WORK/monitor.err" &
monitor=$!
"$LAUNCH" "$scenario" --clock realtime --domain "$ERC_DOMAIN" --record "$WORK/run" --quiet > "$WORK/launch.out" 2>&1 &
launcher=$!
trap 'kill $launcher $monitor 2> /dev/null || true; rm -rf "$WORK"' EXIT
# Once the run is under way (the monitor has seen t >= 7 s).
for _ in $(seq 300); do
  "$PY" -c "import json,sys; l=open(sys.argv[1]).read().splitlines(); sys.exit(0 if l and json.loads(l[-1])['t'] >= 7 else 1)" \
    "$WORK/monitor.jsonl" 2> /dev/null && break
  sleep 0.1
done
"$FAULT" --domain "$ERC_DOMAIN" partition 0,1 2,3,4 > "$WORK/cut.out" 2>&1 || { cat "$WORK/cut.out"; fail "erc-fault partition"; }
cat "$WORK/cut.out"
"$FAULT" --domain "$ERC_DOMAIN" list > "$WORK/list.out" 2>&1 || fail "erc-fault list"
cat "$WORK/list.out"
grep -q "partition \[0, 1\] | \[2, 3, 4\], from" "$WORK/list.out" || fail "list does not show the partition"
sleep 12
"$FAULT" --domain "$ERC_DOMAIN" heal > "$WORK/heal.out" 2>&1 || { cat "$WORK/heal.out"; fail "erc-fault heal"; }
cat "$WORK/heal.out"
set +e
wait $launcher
rc=$?
wait $monitor
set -e
cat "$WORK/launch.out"
[ $rc -eq 0 ] || fail "the run exited $rc"
assert_no_leftovers
"$PY" - "$WORK" <<'PY' || fail "live fault check"
import json, re, sys
work = sys.argv[1]
cut_t = float(re.search(r"revision 1 at t = ([\d.]+) s", open(work + "/cut.out").read()).group(1))
heal_t = float(re.search(r"revision 2 at t = ([\d.]+) s", open(work + "/heal.out").read()).group(1))
# The monitor: the first snapshot with the twelve cross-group links cut (its clock is the world's).
lines = [json.loads(l) for l in open(work + "/monitor.jsonl")]
groups = {0: 0, 1: 0, 2: 1, 3: 1, 4: 1}
cross = {(a, b) for a in groups for b in groups if groups[a] != groups[b]}
shown = [l["t"] for l in lines if l["t"] >= cut_t and cross <= {(x["from"], x["to"]) for x in l["links"] if x["cut"]}]
assert shown, "the monitor never showed the partition"
assert shown[0] - cut_t <= 0.5, f"the monitor showed the partition {shown[0] - cut_t:.2f} s after it was set"
# Agents: each group flags the other stale, and hears every other robot within 2 s of the heal.
out = open(work + "/launch.out").read()
stale = {(int(a), int(p)) for a, p in re.findall(r"erc-agent (\d): peer (\d) stale at", out)}
assert cross <= {(p, a) for a, p in stale}, f"stale pairs: {sorted(stale)}"
again = {}
for a, p, t in re.findall(r"erc-agent (\d): peer (\d) heard again at t = ([\d.]+) s", out):
    if float(t) >= heal_t:
        again.setdefault((int(p), int(a)), float(t))
missing = cross - set(again)
assert not missing, f"links not heard again after the heal: {sorted(missing)}"
late = max(again[k] for k in cross) - heal_t
assert late <= 2.0, f"the last link was heard again {late:.2f} s after the heal"
# The monitor's matrix no longer shows them cut two reports (1 s) after they are heard again.
after = [l for l in lines if l["t"] >= heal_t + late + 1.0]
assert after and not any(x["cut"] for x in after[0]["links"]), "links still cut after the heal"
s = json.load(open(work + "/run/summary.json"))
assert s["outcome"] == "success" and not s["collisions"], (s["outcome"], s["collisions"])
whats = [e["what"] for e in s["faults"]]
assert any(w.startswith("live: partition [0, 1] | [2, 3, 4]") for w in whats), whats
assert any(w.startswith("live: heal") for w in whats), whats
cut_links = [l for l in s["links"] if l["from"] != "world" and l["to"] != "world" and (l["from"], l["to"]) in cross]
assert len(cut_links) == len(cross) and all(l["partitioned"] > 0 for l in cut_links), cut_links
print(f"shown cut {shown[0] - cut_t:.2f} s after the change; every link heard again {late:.2f} s after the heal")
PY
