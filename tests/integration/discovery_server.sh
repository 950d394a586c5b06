#!/usr/bin/env bash
# Server discovery on one host: erc-launch --discovery server starts the two discovery servers
# first and stops them last; the lockstep recording equals the one with simple discovery byte
# for byte, and so does the one with --discovery single-server (server 0 alone); a monitor
# attaches to a realtime swarm as the servers' client; the servers' ports held by another
# program fail the start with one clear line, before anything starts.
source "$(dirname "$0")/lib.sh"
isolate "$@"
MON=$ERC_BUILD/bin/erc-monitor
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --domain "$ERC_DOMAIN" --record "$WORK/simple" --quiet > "$WORK/simple.out" 2>&1 ||
  [ $? -eq 1 ] || { cat "$WORK/simple.out"; fail "the run with simple discovery exited badly"; }
rc=$(status_of "$WORK/server.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --discovery server --domain "$ERC_DOMAIN" --record "$WORK/server" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with the discovery servers exited with $rc"
grep -q "discovery server 0 of DDS domain $ERC_DOMAIN listening on 127.0.0.1:" "$WORK/server.out" || fail "server 0 did not say where it listens"
grep -q "discovery server 1 of DDS domain $ERC_DOMAIN listening on 127.0.0.1:" "$WORK/server.out" || fail "server 1 did not say where it listens"
rows=$(wc -l < "$WORK/simple/steps.csv")
[ "$rows" -gt 100 ] || fail "only $rows rows recorded"
cmp "$WORK/simple/steps.csv" "$WORK/server/steps.csv" || fail "the recording with the discovery servers differs"
cmp "$WORK/simple/metrics.csv" "$WORK/server/metrics.csv" || fail "the metrics with the discovery servers differ"
sleep 0.3
left=$(pgrep -af "erc-(discovery|world|agent).*--domain $ERC_DOMAIN( |\$)" || true)
[ -z "$left" ] || fail "left running after the run: $left"
echo "server discovery: $rows step rows identical to simple discovery"

# Single-server discovery: server 0 alone (no backup), the same recording, nothing left.
rc=$(status_of "$WORK/single.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --discovery single-server --domain "$ERC_DOMAIN" --record "$WORK/single" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with single-server discovery exited with $rc"
grep -q "discovery server 0 of DDS domain $ERC_DOMAIN listening on 127.0.0.1:" "$WORK/single.out" || fail "server 0 did not say where it listens"
grep -q "discovery server 1 of" "$WORK/single.out" && fail "single-server discovery started server 1"
cmp "$WORK/simple/steps.csv" "$WORK/single/steps.csv" || fail "the recording with a single discovery server differs"
sleep 0.3
left=$(pgrep -af "erc-(discovery|world|agent).*--domain $ERC_DOMAIN( |\$)" || true)
[ -z "$left" ] || fail "left running after the single-server run: $left"

# A monitor as the servers' client sees the five robots of a realtime swarm.
"$LAUNCH" "$SCEN/forest-pentagon.yaml" --clock realtime --discovery server --domain "$ERC_DOMAIN" --quiet > "$WORK/rt.out" 2>&1 &
launcher=$!
"$MON" --domain "$ERC_DOMAIN" --discovery server --once --timeout 20 > "$WORK/once.json" || fail "the monitor exited $?"
kill -INT $launcher; wait $launcher || true
"$PY" -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["robots_alive"] == 5, s["robots_alive"]' "$WORK/once.json" ||
  fail "the monitor did not see five robots through the servers"

# Server 1's ports held by another program: a failed start (exit 2) that names them, quickly.
"$PY" - "$ERC_DOMAIN" << 'PYEOF' &
import socket, sys, time
d = int(sys.argv[1]); port = 7400 + 250 * d + 10 + 2 * 119
socks = []
for p in (port, port + 1):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("0.0.0.0", p)); socks.append(s)
time.sleep(15)
PYEOF
holder=$!
sleep 0.5
start=$(date +%s)
rc=$(status_of "$WORK/taken.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --discovery server --domain "$ERC_DOMAIN" --quiet)
took=$(($(date +%s) - start))
kill $holder 2> /dev/null || true
wait $holder 2> /dev/null || true
[ "$rc" -eq 2 ] || fail "a start with server 1's ports taken exited $rc, expected 2"
grep -q "the UDP ports of discovery server 1 .* are taken on this host" "$WORK/taken.out" || fail "no clear line for the taken ports"
[ "$took" -lt 10 ] || fail "the failed start took $took s"
assert_no_leftovers
echo PASS
