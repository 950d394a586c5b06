#!/usr/bin/env bash
# A host cut off mid-run, then healed: a realtime swarm on three hosts (network namespaces), and
# erc-fault on host base cuts host right off (nftables in right's namespace drop every packet but
# loopback's) for longer than run.agent_timeout_s, then heals it. The world's summary records the
# cut-off and the heal with the robots of that host, and loses exactly those robots during the
# cut (which, when) and takes them back after it. Then 30 % loss on host right's links
# (cut-host --loss): 2000 datagrams from base to right arrive at that rate, and the run goes on;
# nothing is left running on any host. Needs root and nftables; skipped without them.
source "$(dirname "$0")/lib.sh"
command -v nft > /dev/null || { echo "SKIP: needs nftables (nft)"; exit 77; }
source "$(dirname "$0")/three_hosts.sh"
FAULT=$ERC_BUILD/bin/erc-fault
fault() { ip netns exec "${hosts[0]}" "$FAULT" --hosts "$WORK/hosts.yaml" --host base --domain "$ERC_DOMAIN" \
  --scenario "$SCEN/safe-pentagon.yaml" --timeout 20 "$@"; }
# At time scale 1 the run (about 40 s of wall time) outlasts the four erc-fault commands and the
# loss probe (about 15 s) with room to spare; at 2 it once ended before the last heal-host.
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --hosts "$WORK/hosts.yaml" --clock realtime --time-scale 1 --domain "$ERC_DOMAIN" \
  --summary "$WORK/s.json" --quiet > "$WORK/run.out" 2>&1 &
launcher=$!
fault cut-host right > "$WORK/cut.out" 2>&1 || { cat "$WORK/cut.out"; fail "cut-host exited $?"; }
cat "$WORK/cut.out"
grep -q "cut off host right (robots 3, 4)" "$WORK/cut.out" || fail "cut-host did not name host right's robots"
sleep 6  # wall seconds: longer than run.agent_timeout_s (5), shorter than twice it (the agents cut off give up)
fault heal-host right > "$WORK/heal.out" 2>&1 || { cat "$WORK/heal.out"; fail "heal-host exited $?"; }
cat "$WORK/heal.out"
# Loss between hosts: 30 % of host right's packets dropped, each on its own.
fault cut-host right --loss 0.3 > "$WORK/loss.out" 2>&1 || { cat "$WORK/loss.out"; fail "cut-host --loss exited $?"; }
cat "$WORK/loss.out"
grep -q "loss 0.3 on host right's links (robots 3, 4)" "$WORK/loss.out" || fail "cut-host --loss did not say what it does"
ip netns exec "${hosts[2]}" "$PY" -c '
import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("10.252.0.3", 47000)); s.settimeout(1.0)
n = 0
try:
    while True: s.recv(64); n += 1
except socket.timeout: pass
print(n)' > "$WORK/received" &
receiver=$!
sleep 0.3
ip netns exec "${hosts[0]}" "$PY" -c '
import socket, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
for i in range(2000):
    s.sendto(b"x", ("10.252.0.3", 47000))
    if i % 100 == 0: time.sleep(0.005)'
wait $receiver
got=$(cat "$WORK/received")
echo "30 % loss on host right: $got of 2000 datagrams arrived"
# 1400 expected; 3.5 standard deviations (20.5) either side.
[ "$got" -ge 1328 ] && [ "$got" -le 1472 ] || fail "$got of 2000 datagrams arrived through 30 % loss"
fault heal-host right > "$WORK/heal2.out" 2>&1 || { cat "$WORK/heal2.out"; fail "heal-host after the loss exited $?"; }
rc=0
wait $launcher || rc=$?
cat "$WORK/run.out"
echo "the run exited with $rc"
[ -s "$WORK/s.json" ] || fail "no summary"
"$PY" "$(dirname "$0")/cut_report.py" "$WORK/s.json" --event "live: loss 0.3 on host right's links (robots 3, 4)" ||
  fail "the summary does not report the cut-off and the loss as they happened"
assert_hosts_empty "after the run"
ip netns exec "${hosts[2]}" nft list tables | grep -q erc_cut && fail "the cut-off rules were left in host right's namespace"
echo PASS
