#!/usr/bin/env bash
# run.mcap read by the ecosystem's own libraries (tests/interop/check_recording.mjs: @mcap/core's
# indexed reader with every CRC, @foxglove/omgidl-serialization with the file's own schemas): a
# faulted paper run (every link faulted, the world's included, and a partition) recorded by the
# in-process runner and by a lockstep swarm, the two files byte-identical and each equal to its
# CSV files; a realtime swarm's recording with the header stamps as sent; an experiment's kept
# trial; and the file erc-mcap makes for a recording without one (an agent restarted: braked rows).
source "$(dirname "$0")/lib.sh"
isolate "$@"
INTEROP=$ERC_TOP/tests/interop
[ -d "$INTEROP/node_modules/@mcap/core" ] ||
  fail "the interop tests' npm packages are not installed: run deploy/install-deps.sh test"
check() { node "$INTEROP/check_recording.mjs" "$@" || fail "check_recording.mjs $*"; }

cat "$SCEN/safe-pentagon.yaml" - > "$WORK/faulted.yaml" <<'YAML'
faults:
  seed: 7
  network:
    - {from: "*", to: "*", loss: 0.2, delay_ms: 60, jitter_ms: 20}
  partitions:
    - {groups: [[0, 1], [2, 3, 4]], at_s: 8, until_s: 12}
YAML
"$SIM" "$WORK/faulted.yaml" --set time.limit_s=25 --record "$WORK/sim" --quiet || [ $? -eq 1 ] || fail "erc-sim exited $?"
rc=$(status_of "$WORK/launch.out" "$LAUNCH" "$WORK/faulted.yaml" --set time.limit_s=25 --domain "$ERC_DOMAIN" --record "$WORK/lockstep" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the faulted lockstep run exited $rc"
[ -s "$WORK/sim/faults.csv" ] || fail "the run had no faults: the check would prove less"
cmp "$WORK/sim/steps.csv" "$WORK/lockstep/steps.csv" || fail "steps.csv differs between the runners"
cmp "$WORK/sim/run.mcap" "$WORK/lockstep/run.mcap" || fail "run.mcap differs between in-process and lockstep"
check "$WORK/sim"
check "$WORK/lockstep"

# Realtime: the headers keep the processes' incarnations and wall-clock stamps.
rc=$(status_of "$WORK/rt.out" "$LAUNCH" "$SCEN/safe-pentagon.yaml" --clock realtime --time-scale 4 --set time.limit_s=10 \
       --domain "$ERC_DOMAIN" --record "$WORK/realtime" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the realtime run exited $rc"
check "$WORK/realtime" --stamps kept

# An experiment's kept trial (in-process) has its run.mcap too.
"$ERC_BUILD/bin/erc-experiment" --scenario "$SCEN/paper-pentagon.yaml" --trials 1 --inprocess --record --quiet \
  --out "$WORK/experiment" > /dev/null 2>&1 ||
  fail "erc-experiment exited $?"
trial=$(dirname "$(find "$WORK/experiment" -name run.mcap | head -1)")
[ -n "$trial" ] && [ "$trial" != . ] || fail "the experiment's trial has no run.mcap"
check "$trial"

# A recording without run.mcap (as before recordings had one): erc-mcap writes it from the CSV
# files, with every state an agent decided; it does not replace a file that is there.
"$SIM" "$SCEN/safe-vshape-restart.yaml" --record "$WORK/older" --quiet || fail "erc-sim exited $?"
grep -q ",braking," "$WORK/older/steps.csv" || fail "no braked rows: the check would prove less"
rm "$WORK/older/run.mcap"
"$ERC_BUILD/bin/erc-mcap" "$WORK/older" || fail "erc-mcap exited $?"
check "$WORK/older" --from-csv
rc=0
"$ERC_BUILD/bin/erc-mcap" "$WORK/older" 2> "$WORK/again.err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "run.mcap exists" "$WORK/again.err" || fail "erc-mcap replaced a file (exit $rc)"
[ ! -e "$WORK/older/run.mcap.tmp" ] || fail "a temporary file was left"
assert_no_leftovers
echo PASS
