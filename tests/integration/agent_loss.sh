#!/usr/bin/env bash
# kill -9 of one agent mid-run: the launcher ends the run within 10 s with agent_lost naming the
# robot, exit code 1, and nothing left running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --clock realtime --time-scale 1 --domain "$ERC_DOMAIN" \
  --summary "$WORK/s.json" --quiet > "$WORK/out" 2>&1 &
launcher=$!
# Wait until robot 2's agent runs and the swarm has moved for a second.
for _ in $(seq 100); do pgrep -f "erc-agent .* --id 2 --domain $ERC_DOMAIN( |\$)" > /dev/null && break; sleep 0.1; done
sleep 3
victim=$(pgrep -f "erc-agent .* --id 2 --domain $ERC_DOMAIN( |\$)") || fail "agent 2 not running"
kill -9 "$victim"
killed_at=$(date +%s.%N)
set +e
wait $launcher
rc=$?
set -e
took=$("$PY" -c "import time,sys; print('%.1f' % (time.time() - float(sys.argv[1])))" "$killed_at")
cat "$WORK/out"
[ $rc -eq 1 ] || fail "exit code $rc, expected 1"
[ "$(json "$WORK/s.json" outcome)" = agent_lost ] || fail "outcome $(json "$WORK/s.json" outcome)"
[ "$(json "$WORK/s.json" lost_robots)" = "[2]" ] || fail "lost robots $(json "$WORK/s.json" lost_robots)"
grep -q "robot 2" "$WORK/out" || fail "the result does not name robot 2"
"$PY" -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 10.0 else 1)" "$took" || fail "took $took s"
echo "run ended $took s after the kill"
assert_no_leftovers
echo PASS
