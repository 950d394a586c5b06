#!/usr/bin/env bash
# One fault model on both clocks: the safe pentagon with 20 % loss and 60 +- 40 ms delay (a jitter
# above the 50 ms step, so that messages overtake), run in-process in simulated time and realtime
# on real packets (time scale 1); the shares of the messages sent that were delivered, dropped and
# overtaken agree for each kind of link: with every link faulted, the world's two kinds
# (world->robot, robot->world); with the robots' links faulted, robot-robot.
# Not yet robot-robot with the world's links faulted too: a realtime agent sends its state when
# its odometry arrives (the world's jitter spreads those times, and states a few ms apart then
# overtake more: 8.5 % against 4.3 % in simulated time, where every state leaves at its step's
# time); the simulated runs do not model when a state leaves yet.
# Where: the pentagon's formation four times its size (neighbours 4.7 m apart, starting in their
# slots) on an open field 80 m long, so that every run lasts its whole 40 s: a contact would end
# it early and leave too few messages to compare, and with every link faulted the safe preset
# does touch (docs/faults.md: not safe yet; at the paper's size a realtime run here touched at
# 6.7 s). What is compared is the links', not the controller's.
# How close: each message is dropped, or not, by its own draw, so a share over n messages has a
# binomial standard deviation; two runs agree when their shares are within 4.5 standard
# deviations of the difference (sqrt(p (1 - p) (1/n1 + 1/n2)), p pooled): a chance failure about
# once in 150,000 comparisons. With a kind's 3,000-4,000 messages (the world's; realtime agents
# command only on new odometry) that is 4.0-4.7 points for the shares of 20-75 %, 2.2-2.3 for
# those of 5 %; with robot-robot's 16,000, 2.0 and 1.0. Per kind, not per link: a link's 600-800 messages would
# leave 9 points.
source "$(dirname "$0")/lib.sh"
isolate "$@"
# compare NAME RULE KINDS...: one run on each clock with RULE, the shares of KINDS compared.
compare() {
  local name=$1 rule=$2
  shift 2
  "$PY" - "$SCEN/safe-pentagon.yaml" > "$WORK/$name.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
scale = 4.0
offsets = [[scale * o[0], scale * o[1], 0.0] for o in s["task"]["offsets"]]
s["task"]["offsets"] = offsets
s["robots"]["starts"] = [[-14.0 + o[0], 3.0 + o[1], 0.0] for o in offsets]
s.update(name="open-pentagon", map={"arena": {"x": [-20, 60], "y": [-6, 12]}, "obstacles": []}, goal={"x": 58.0})
yaml.safe_dump(s, sys.stdout, sort_keys=False)
PY
  cat >> "$WORK/$name.yaml" <<YAML
faults:
  seed: 9
  network:
    - $rule
YAML
  local limit=(--set time.limit_s=40) rc=0
  "$SIM" "$WORK/$name.yaml" "${limit[@]}" --record "$WORK/$name-sim" --quiet || rc=$?
  [ $rc -le 1 ] || fail "erc-sim exited $rc ($name)"
  local before
  before=$(cpu_ticks)
  rc=$(status_of "$WORK/$name-launch.out" "$LAUNCH" "$WORK/$name.yaml" "${limit[@]}" --set run.clock=realtime \
    --set run.time_scale=1 --domain "$ERC_DOMAIN" --record "$WORK/$name-realtime" --quiet)
  echo "$name: CPU steal during the realtime run $(steal_percent "$before" "$(cpu_ticks)") %"
  [ "$rc" -le 1 ] || fail "the realtime run exited $rc ($name)"
  "$PY" - "$WORK/$name-sim/summary.json" "$WORK/$name-realtime/summary.json" "$@" <<'PY' || fail "the clocks' shares differ ($name)"
import json, math, sys
def kind(link):
    return "world->robot" if link["from"] == "world" else "robot->world" if link["to"] == "world" else "robot-robot"
compared = sys.argv[3:]
shares, sent = {}, {}
for clock, path in (("in-process", sys.argv[1]), ("realtime", sys.argv[2])):
    s = json.load(open(path))
    print(f"{clock}: {s['outcome']}, {len(s['collisions'])} collisions {s['collisions']}")
    kinds = {}
    for l in s["links"]:
        k = kinds.setdefault(kind(l), {"links": 0, "sent": 0, "delivered": 0, "dropped": 0, "overtaken": 0})
        k["links"] += 1
        for f in ("sent", "delivered", "dropped", "overtaken"):
            k[f] += l.get(f, 0)
    assert {k: v["links"] for k, v in kinds.items()} == {"robot-robot": 20, "world->robot": 5, "robot->world": 5}, kinds
    for k, v in sorted(kinds.items()):
        sent[clock, k] = v["sent"]
        shares[clock, k] = {f: 100 * v[f] / v["sent"] for f in ("delivered", "dropped", "overtaken")}
        print(f"  {k:13s} {v['sent']:6d} sent: " + ", ".join(f"{f} {p:5.2f} %" for f, p in shares[clock, k].items()))
bad = []
for k in compared:
    n1, n2 = sent["in-process", k], sent["realtime", k]
    assert min(n1, n2) >= 2000, f"{k}: too few messages to compare ({n1} in-process, {n2} realtime)"
    for f, a in shares["in-process", k].items():
        b = shares["realtime", k][f]
        p = (a * n1 + b * n2) / (100 * (n1 + n2))
        bound = 100 * 4.5 * math.sqrt(p * (1 - p) * (1 / n1 + 1 / n2))
        print(f"  {k} {f}: in-process {a:.2f} %, realtime {b:.2f} %, apart {abs(a - b):.2f}, bound {bound:.2f} points")
        if abs(a - b) > bound:
            bad.append(f"{k} {f}: in-process {a:.2f} %, realtime {b:.2f} %, bound {bound:.2f} points")
assert not bad, "further apart than chance allows: " + "; ".join(bad)
PY
}
compare every-link '{from: "*", to: "*", loss: 0.2, delay_ms: 60, jitter_ms: 40}' "world->robot" "robot->world"
compare robot-links '{from: robots, to: robots, loss: 0.2, delay_ms: 60, jitter_ms: 40}' "robot-robot"
assert_no_leftovers
echo PASS
