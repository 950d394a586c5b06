#!/usr/bin/env bash
# 25 robots as 26 processes (deploy/scenarios/open-25.yaml, lockstep): every one starts, the run
# reaches the goal, and the recording equals the in-process runner's byte for byte.
source "$(dirname "$0")/lib.sh"
isolate "$@"
MON=$ERC_BUILD/bin/erc-monitor
rc=$(status_of "$WORK/out" "$LAUNCH" "$SCEN/open-25.yaml" --domain "$ERC_DOMAIN" --record "$WORK/multi" --summary "$WORK/summary.json" --quiet)
[ "$rc" -eq 0 ] || fail "the 25-robot run exited with $rc"
[ "$(json "$WORK/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/summary.json" outcome)"
"$SIM" "$SCEN/open-25.yaml" --record "$WORK/sim" --quiet || fail "erc-sim exited badly"
rows=$(wc -l < "$WORK/multi/steps.csv")
[ "$rows" -gt $((25 * 300)) ] || fail "only $rows rows recorded"
cmp "$WORK/multi/steps.csv" "$WORK/sim/steps.csv" || fail "the 25-robot recording differs from the in-process runner's"
cmp "$WORK/multi/metrics.csv" "$WORK/sim/metrics.csv" || fail "the 25-robot metrics differ from the in-process runner's"
echo "25 robots: $rows step rows identical to the in-process run (start-up $(json "$WORK/summary.json" startup_wall_s) s)"

# With a communication range of 3 m (each robot's states go only to the robots near it, in DDS
# partitions that follow the world's lists): the run still equals the in-process runner's, which
# hears only the robots in range, and differs from the run where everyone hears everyone. A
# monitor, which reads every partition, sees all 25 robots.
ranged=(--set sensing.comm_range_m=3)
"$MON" --domain "$ERC_DOMAIN" --json --interval 0.25 --timeout 60 > "$WORK/mon.jsonl" &
mon=$!
sleep 1
rc=$(status_of "$WORK/out-ranged" "$LAUNCH" "$SCEN/open-25.yaml" --domain "$ERC_DOMAIN" "${ranged[@]}" --set run.start_delay_s=2 \
  --record "$WORK/multi-ranged" --summary "$WORK/summary-ranged.json" --quiet)
[ "$rc" -eq 0 ] || fail "the 25-robot run with a range exited with $rc"
wait $mon || fail "the monitor exited $?"
"$SIM" "$SCEN/open-25.yaml" "${ranged[@]}" --set run.start_delay_s=2 --record "$WORK/sim-ranged" --quiet || fail "erc-sim exited badly (range)"
cmp "$WORK/multi-ranged/steps.csv" "$WORK/sim-ranged/steps.csv" || fail "the recording with a range differs from the in-process runner's"
cmp "$WORK/multi-ranged/metrics.csv" "$WORK/sim-ranged/metrics.csv" || fail "the metrics with a range differ from the in-process runner's"
! cmp -s "$WORK/multi-ranged/steps.csv" "$WORK/multi/steps.csv" || fail "the range changed nothing: every robot still heard every robot"
seen=$("$PY" -c 'import json,sys; print(max(json.loads(l)["robots_alive"] for l in open(sys.argv[1]) if l.strip()))' "$WORK/mon.jsonl")
[ "$seen" -eq 25 ] || fail "the monitor saw at most $seen of 25 robots in the run with a range"
assert_no_leftovers
echo "25 robots, range 3 m: identical to the in-process run, the monitor saw $seen robots (start-up $(json "$WORK/summary-ranged.json" startup_wall_s) s)"
echo PASS
