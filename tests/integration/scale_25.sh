#!/usr/bin/env bash
# 25 robots as 26 processes (deploy/scenarios/open-25.yaml, lockstep): every one starts, the run
# reaches the goal, and the recording equals the in-process runner's byte for byte.
source "$(dirname "$0")/lib.sh"
isolate "$@"
rc=$(status_of "$WORK/out" "$LAUNCH" "$SCEN/open-25.yaml" --domain "$ERC_DOMAIN" --record "$WORK/multi" --summary "$WORK/summary.json" --quiet)
[ "$rc" -eq 0 ] || fail "the 25-robot run exited with $rc"
[ "$(json "$WORK/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/summary.json" outcome)"
"$SIM" "$SCEN/open-25.yaml" --record "$WORK/sim" --quiet || fail "erc-sim exited badly"
rows=$(wc -l < "$WORK/multi/steps.csv")
[ "$rows" -gt $((25 * 300)) ] || fail "only $rows rows recorded"
cmp "$WORK/multi/steps.csv" "$WORK/sim/steps.csv" || fail "the 25-robot recording differs from the in-process runner's"
cmp "$WORK/multi/metrics.csv" "$WORK/sim/metrics.csv" || fail "the 25-robot metrics differ from the in-process runner's"
assert_no_leftovers
echo "25 robots: $rows step rows identical to the in-process run (start-up $(json "$WORK/summary.json" startup_wall_s) s)"
echo PASS
