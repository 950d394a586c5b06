#!/usr/bin/env bash
# Two lockstep runs of the same scenario give byte-identical recordings (steps.csv, the world's
# metrics.csv), equal to the in-process runner's, for both update orders.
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
  metric_rows=$(wc -l < "$WORK/a-$update/metrics.csv")
  [ "$metric_rows" -eq $(( (rows - 1) / 5 + 1 )) ] || fail "$update: $metric_rows metrics rows for $rows step rows of 5 robots"
  cmp "$WORK/a-$update/metrics.csv" "$WORK/b-$update/metrics.csv" || fail "$update: two lockstep runs' metrics differ"
  cmp "$WORK/a-$update/metrics.csv" "$WORK/sim-$update/metrics.csv" || fail "$update: lockstep metrics differ from the in-process runner's"
  cmp "$WORK/a-$update/scenario.yaml" "$WORK/sim-$update/scenario.yaml" || fail "$update: resolved scenarios differ"
  echo "$update: $rows step rows and $metric_rows metrics rows identical in two distributed runs and the in-process run"
done
assert_no_leftovers
echo PASS
