#!/usr/bin/env bash
# The live view for Foxglove, watched with Foxglove's own client library
# (tests/interop/check_live.mjs, @foxglove/ws-protocol): erc-launch --foxglove starts a monitor
# that serves a realtime swarm on 127.0.0.1 only; a client receives the map, the robots in the
# scene and every robot's state within 2 s of subscribing, and keeps its rates while a second
# client that never reads is connected. A port in use is refused before anything starts.
source "$(dirname "$0")/lib.sh"
isolate "$@"
INTEROP=$ERC_TOP/tests/interop
[ -d "$INTEROP/node_modules/@foxglove/ws-protocol" ] ||
  fail "the interop tests' npm packages are not installed: run deploy/install-deps.sh test"
port=$((18000 + ERC_DOMAIN))

"$LAUNCH" "$SCEN/safe-pentagon.yaml" --clock realtime --time-scale 1 --set time.limit_s=20 --domain "$ERC_DOMAIN" \
  --foxglove "$port" --quiet > "$WORK/launch.out" 2>&1 &
launcher=$!
for _ in $(seq 100); do
  ss -ltn | grep -q ":$port " && break
  sleep 0.1
done
listening=$(ss -ltn | awk -v p=":$port" '$4 ~ p"$" { print $4 }')
[ "$listening" = "127.0.0.1:$port" ] || fail "the live view listens on '$listening', expected 127.0.0.1:$port only"
node "$INTEROP/check_live.mjs" "ws://127.0.0.1:$port" 5 4 || fail "check_live.mjs"
rc=0
wait "$launcher" || rc=$?
cat "$WORK/launch.out" >&2
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the launcher exited $rc"  # 1: the 20 s limit came first
grep -q "foxglove: serving the live view on ws://127.0.0.1:$port" "$WORK/launch.out" || fail "no line about the live view"
grep -Eq "foxglove: 2 clients connected, [0-9]+ messages sent, [0-9]+ dropped for slow clients" "$WORK/launch.out" ||
  fail "no count of the live view's clients"

# A port in use: refused before anything starts.
python3 -c 'import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", int(sys.argv[1]))); s.listen(); time.sleep(30)' "$port" &
holder=$!
sleep 0.3
rc=0
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --domain "$ERC_DOMAIN" --foxglove "$port" > "$WORK/busy.out" 2>&1 || rc=$?
kill "$holder"
[ "$rc" -eq 2 ] || fail "a busy port: exit $rc, expected 2"
grep -q "foxglove: cannot listen on 127.0.0.1:$port" "$WORK/busy.out" || { cat "$WORK/busy.out" >&2; fail "no line about the busy port"; }
assert_no_leftovers
echo PASS
