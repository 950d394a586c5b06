#!/usr/bin/env bash
# Two lockstep runs of the same scenario give byte-identical recordings (steps.csv, the world's
# metrics.csv, run.mcap), equal to the in-process runner's, for both update orders; and so does a run whose
# robots sense each other's bodies.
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
  cmp "$WORK/a-$update/run.mcap" "$WORK/b-$update/run.mcap" || fail "$update: two lockstep runs' run.mcap differ"
  cmp "$WORK/a-$update/run.mcap" "$WORK/sim-$update/run.mcap" || fail "$update: lockstep run.mcap differs from the in-process runner's"
  echo "$update: $rows step rows, $metric_rows metrics rows and run.mcap identical in two distributed runs and the in-process run"
done
# The robot points of the range scan travel over DDS as in the in-process runner: with the
# sequential update a robot sees the earlier robots' next states while its sensor sees their
# bodies now, so the sensed bodies change the run (checked against a run that ignores them),
# and the distributed run still equals the in-process one.
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --update sequential --domain "$ERC_DOMAIN" --record "$WORK/sensed" --quiet > /dev/null || fail "sensed-robots run exited badly"
"$SIM" "$SCEN/safe-pentagon.yaml" --update sequential --record "$WORK/sim-sensed" --quiet || fail "erc-sim sensed-robots run exited badly"
"$SIM" "$SCEN/safe-pentagon.yaml" --update sequential --set controller.avoid_sensed_robots=false --record "$WORK/sim-unsensed" --quiet || fail "erc-sim run without sensed robots exited badly"
grep -q "detect_robots: true" "$WORK/sensed/scenario.yaml" || fail "the run did not sense robots"
! cmp -s "$WORK/sim-sensed/steps.csv" "$WORK/sim-unsensed/steps.csv" || fail "sensed robots changed nothing: the check would prove nothing"
cmp "$WORK/sensed/steps.csv" "$WORK/sim-sensed/steps.csv" || fail "sensed robots: lockstep differs from the in-process runner"
cmp "$WORK/sensed/metrics.csv" "$WORK/sim-sensed/metrics.csv" || fail "sensed robots: lockstep metrics differ from the in-process runner's"
cmp "$WORK/sensed/run.mcap" "$WORK/sim-sensed/run.mcap" || fail "sensed robots: lockstep run.mcap differs from the in-process runner's"
echo "sensed robots (safe-pentagon, sequential): distributed run identical to the in-process run"
assert_no_leftovers
echo PASS
