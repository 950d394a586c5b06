#!/usr/bin/env bash
# Two lockstep runs of the same scenario give byte-identical recordings, equal to the
# in-process runner's, for both update orders.
source "$(dirname "$0")/lib.sh"
isolate "$@"
for update in simultaneous sequential; do
  "$LAUNCH" "$SCEN/paper-pentagon.yaml" --update $update --domain "$ERC_DOMAIN" --record "$WORK/a-$update" --quiet > /dev/null || [ $? -eq 1 ] || fail "run a exited badly"
  "$LAUNCH" "$SCEN/paper-pentagon.yaml" --update $update --domain "$ERC_DOMAIN" --record "$WORK/b-$update" --quiet > /dev/null || [ $? -eq 1 ] || fail "run b exited badly"
  "$SIM" "$SCEN/paper-pentagon.yaml" --update $update --record "$WORK/sim-$update" --quiet || [ $? -eq 1 ] || fail "erc-sim exited badly"
  rows=$(wc -l < "$WORK/a-$update/steps.csv")
  [ "$rows" -gt 100 ] || fail "$update: only $rows rows recorded"
  cmp "$WORK/a-$update/steps.csv" "$WORK/b-$update/steps.csv" || fail "$update: two lockstep runs differ"
  cmp "$WORK/a-$update/steps.csv" "$WORK/sim-$update/steps.csv" || fail "$update: lockstep differs from the in-process runner"
  cmp "$WORK/a-$update/scenario.yaml" "$WORK/sim-$update/scenario.yaml" || fail "$update: resolved scenarios differ"
  echo "$update: $rows rows identical in two distributed runs and the in-process run"
done
assert_no_leftovers
echo PASS
