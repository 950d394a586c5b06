#!/usr/bin/env bash
# The realtime world stopped (SIGSTOP) three times for 0.3 s mid-run, at time scale 2: each stall
# is 12 ticks it does not run back to back afterwards with the commands of before the stall (a
# burst that would have held them past run.command_timeout_s and braked every robot); its
# cadence starts again, it reports the stalls, and the run ends as without them: success, no
# robot braking, nothing left running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
goal=-4
before=$(cpu_ticks)
# Hold a late command up to the timeout (as in agent_loss): a tick or two late on a loaded
# machine is not what this test is about.
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --clock realtime --time-scale 2 --set run.stale_command=hold \
  --set goal.x=$goal --domain "$ERC_DOMAIN" --record "$WORK/rec" > "$WORK/out" 2>&1 &
launcher=$!
wait_for_run_start
world=$(pgrep -f "erc-world .*--domain $ERC_DOMAIN( |\$)") || fail "the world is not running"
trap 'kill -CONT "$world" 2> /dev/null || true; rm -rf "$WORK"' EXIT  # never left stopped
for _ in 1 2 3; do
  sleep 1
  kill -STOP "$world"; sleep 0.3; kill -CONT "$world"
done
finish_run $launcher "$before"
[ "$(json "$WORK/rec/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/rec/summary.json" outcome)"
stalls=$(sed -n 's/.*the world stalled \([0-9]*\) times (simulated time \([0-9.]*\) s of wall time behind).*/\1 \2/p' "$WORK/out")
[ -n "$stalls" ] || fail "the world did not report its stalls"
read -r count behind <<< "$stalls"
[ "$count" -ge 3 ] || fail "the world reported $count stalls, expected at least 3"
# Each stall drops its 0.3 s but for at most two periods (25 ms each).
awk -v b="$behind" 'BEGIN { exit !(b >= 0.75) }' || fail "simulated time only $behind s behind, expected at least 0.75 s"
"$PY" - "$WORK/rec/steps.csv" <<'PYEOF' || fail "a robot braked"
import csv, sys
braked = sorted({(r["robot"], r["t"]) for r in csv.DictReader(open(sys.argv[1])) if r["mode"] == "braking"})
print(f"{len(braked)} braking rows" + (f", first: robot {braked[0][0]} at t = {braked[0][1]} s" if braked else ""))
sys.exit(1 if braked else 0)
PYEOF
assert_no_leftovers
echo PASS
