#!/usr/bin/env bash
# One fault model on both clocks: the safe pentagon with 20 % loss and 60 +- 40 ms delay (a jitter
# above the 50 ms step, so that messages overtake), run in-process in simulated time and realtime
# on real packets (time scale 1), the shares of the messages sent that were delivered, dropped and
# overtaken agree within 3 percentage points for each kind of link: with every link faulted, the
# world's two kinds (world->robot, robot->world); with the robots' links faulted, robot-robot.
# Not yet robot-robot with the world's links faulted too: a realtime agent sends its state when
# its odometry arrives (the world's jitter spreads those times, and states a few ms apart then
# overtake more: 8.5 % against 4.3 % in simulated time, where every state leaves at its step's
# time); the simulated runs do not model when a state leaves yet.
# Per kind, not per link: in 40 s a link carries 600-800 messages, and a share of 20 % of them
# has a binomial standard deviation of 1.4-1.6 points in each run, about 2 points for the
# difference of the two; a 3-point bound on each of 30 links would fail by chance in nearly every
# run. A kind's 3,000-4,000 (the world's; realtime agents command only on new odometry) to 16,000
# (robot-robot) messages bring that difference's deviation down to 1 and 0.5 points. The run may
# end in timeout and its collisions are not what this checks: both are printed.
source "$(dirname "$0")/lib.sh"
isolate "$@"
# compare NAME RULE KINDS...: one run on each clock with RULE, the shares of KINDS compared.
compare() {
  local name=$1 rule=$2
  shift 2
  cat "$SCEN/safe-pentagon.yaml" - > "$WORK/$name.yaml" <<YAML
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
import json, sys
def kind(link):
    return "world->robot" if link["from"] == "world" else "robot->world" if link["to"] == "world" else "robot-robot"
compared = sys.argv[3:]
shares = {}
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
        shares[clock, k] = {f: 100 * v[f] / v["sent"] for f in ("delivered", "dropped", "overtaken")}
        print(f"  {k:13s} {v['sent']:6d} sent: " + ", ".join(f"{f} {p:5.2f} %" for f, p in shares[clock, k].items()))
bad = [f"{k} {f}: in-process {a:.2f} %, realtime {shares['realtime', k][f]:.2f} %"
       for k in compared for f, a in shares["in-process", k].items() if abs(a - shares["realtime", k][f]) > 3.0]
assert not bad, "more than 3 points apart: " + "; ".join(bad)
PY
}
compare every-link '{from: "*", to: "*", loss: 0.2, delay_ms: 60, jitter_ms: 40}' "world->robot" "robot->world"
compare robot-links '{from: robots, to: robots, loss: 0.2, delay_ms: 60, jitter_ms: 40}' "robot-robot"
assert_no_leftovers
echo PASS
