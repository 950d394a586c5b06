#!/usr/bin/env bash
# The dashboard in a real terminal (tmux): robots, modes and metrics appear, a killed agent shows
# as lost within 2 s, and q quits.
source "$(dirname "$0")/lib.sh"
command -v tmux > /dev/null || { echo "SKIP: no tmux"; exit 77; }
isolate "$@"
MON=$ERC_BUILD/bin/erc-monitor
export TMUX_TMPDIR=$WORK   # a tmux server of this test's own
unset TMUX                 # also when the suite runs inside tmux: else kill-server ends the user's
session=erc-mon-$ERC_DOMAIN
scenario=$SCEN/forest-pentagon.yaml
"$LAUNCH" "$scenario" --clock realtime --domain "$ERC_DOMAIN" --quiet > "$WORK/launch.out" 2>&1 &
launcher=$!
cleanup_all() { tmux kill-server 2> /dev/null || true; kill -INT $launcher 2> /dev/null || true; wait $launcher 2> /dev/null || true; rm -rf "$WORK"; }
trap cleanup_all EXIT
tmux new-session -d -s "$session" -x 80 -y 24 "$MON --domain $ERC_DOMAIN --scenario $scenario"
screen() { tmux capture-pane -p -t "$session"; }
for _ in $(seq 100); do screen | grep -q "robots 5/5.*RUNNING" && break; sleep 0.1; done
sleep 1
screen > "$WORK/screen1"
cat "$WORK/screen1"
grep -q "robots 5/5" "$WORK/screen1" || fail "header does not show 5 of 5 robots"
grep -q "RUNNING" "$WORK/screen1" || fail "no run phase"
grep -Eq "order +polar [01]\.[0-9]{3}" "$WORK/screen1" || fail "no order"
grep -Eq "safety robots [0-9]+\.[0-9]{3} m" "$WORK/screen1" || fail "no robot distance"
grep -Eq "obstacles [0-9]+\.[0-9]{3} m" "$WORK/screen1" || fail "no clearance"
for id in 0 1 2 3 4; do
  grep -Eq "^ +$id (formation|tailgating) " "$WORK/screen1" || fail "robot $id row missing"
done
victim=$(pgrep -f "erc-agent .* --id 3 --domain $ERC_DOMAIN( |\$)") || fail "agent 3 not running"
kill -9 "$victim"
killed=$(date +%s.%N)
lost=""
for _ in $(seq 40); do
  if screen | grep -Eq "^ +3 LOST"; then lost=$(date +%s.%N); break; fi
  sleep 0.05
done
[ -n "$lost" ] || { screen; fail "robot 3 not shown as lost"; }
took=$("$PY" -c "import sys; print('%.2f' % (float(sys.argv[2]) - float(sys.argv[1])))" "$killed" "$lost")
echo "robot 3 shown as lost $took s after kill -9"
"$PY" -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 2.0 else 1)" "$took" || fail "took $took s"
screen | grep -q "robot 3 LOST" || fail "no LOST event in the log"
tmux send-keys -t "$session" q
for _ in $(seq 40); do tmux has-session -t "$session" 2> /dev/null || break; sleep 0.05; done
tmux has-session -t "$session" 2> /dev/null && fail "q did not quit"
echo PASS
