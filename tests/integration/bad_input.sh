#!/usr/bin/env bash
# Bad input: one clear line, exit code 2, and no process started.
source "$(dirname "$0")/lib.sh"
isolate "$@"
printf 'robots:\n  count: 2\ncontroller:\n  lamda: 8\n' > "$WORK/bad.yaml"
set +e
"$LAUNCH" "$WORK/bad.yaml" --domain "$ERC_DOMAIN" > "$WORK/out" 2>&1; rc=$?
set -e
cat "$WORK/out"
[ $rc -eq 2 ] || fail "exit code $rc, expected 2"
grep -q "bad.yaml:4: controller.lamda: expected one of" "$WORK/out" || fail "message"
set +e
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --set controller.lambda=1 --domain "$ERC_DOMAIN" > "$WORK/out2" 2>&1; rc=$?
"$LAUNCH" "$WORK/missing.yaml" --domain "$ERC_DOMAIN" > "$WORK/out3" 2>&1; rc3=$?
set -e
cat "$WORK/out2" "$WORK/out3"
[ $rc -eq 2 ] && [ $rc3 -eq 2 ] || fail "exit codes $rc $rc3"
grep -q "controller.lambda: expected a number in (2, 10000\], found 1" "$WORK/out2" || fail "override message"
grep -q "missing.yaml: cannot read" "$WORK/out3" || fail "missing file message"
# An unknown robot id is refused before any DDS participant exists: with a profiles file that
# is no XML, a participant would fail on it, so only the id check can speak here.
echo "not XML" > "$WORK/broken-profiles.xml"
set +e
"$ERC_BUILD/bin/erc-agent" "$SCEN/paper-pentagon.yaml" --id 7 --domain "$ERC_DOMAIN" \
  --dds-profiles "$WORK/broken-profiles.xml" > "$WORK/out4" 2>&1; rc=$?
set -e
cat "$WORK/out4"
[ $rc -eq 2 ] || fail "unknown --id: exit code $rc, expected 2"
[ "$(wc -l < "$WORK/out4")" -eq 1 ] || fail "unknown --id: expected one line"
grep -qx "erc-agent 7: error: --id: expected one of the robot ids of scenario paper-pentagon (0, 1, 2, 3, 4), found 7" \
  "$WORK/out4" || fail "unknown --id message"
# An agent program that does not run the scenario's controller: refused before anything starts.
printf '#!/bin/sh\necho apf\n' > "$WORK/apf-only"
chmod +x "$WORK/apf-only"
set +e
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --agent-bin "$WORK/apf-only" --domain "$ERC_DOMAIN" > "$WORK/out5" 2>&1; rc=$?
set -e
cat "$WORK/out5"
[ $rc -eq 2 ] || fail "--agent-bin: exit code $rc, expected 2"
grep -qx "erc-launch: error: --agent-bin $WORK/apf-only: expected a program that runs controller erc, found one that lists apf" \
  "$WORK/out5" || fail "--agent-bin message"
# erc-fault: bad ids and actions are refused before it looks for a swarm; no swarm is exit 1.
FAULT=$ERC_BUILD/bin/erc-fault
set +e
"$FAULT" --domain "$ERC_DOMAIN" partition 0,1 2,x > "$WORK/f1" 2>&1; rf1=$?
"$FAULT" --domain "$ERC_DOMAIN" pause w --for 2 > "$WORK/f2" 2>&1; rf2=$?
"$FAULT" --domain "$ERC_DOMAIN" --timeout 1 list > "$WORK/f3" 2>&1; rf3=$?
set -e
cat "$WORK/f1" "$WORK/f2" "$WORK/f3"
[ $rf1 -eq 2 ] && [ $rf2 -eq 2 ] && [ $rf3 -eq 1 ] || fail "erc-fault exit codes $rf1 $rf2 $rf3, expected 2 2 1"
grep -qx 'erc-fault: error: expected robot ids or world separated by commas (e.g. 0,1,world), found "2,x"' "$WORK/f1" \
  || fail "erc-fault group message"
grep -qx "erc-fault: error: the world can only be killed, not paused or restarted" "$WORK/f2" || fail "erc-fault world message"
grep -qx "erc-fault: error: no swarm on domain $ERC_DOMAIN: no world status within 1 s" "$WORK/f3" || fail "erc-fault no-swarm message"
# Hosts files: file:line errors, checked against the scenario, before anything starts.
printf 'hosts:\n  - {name: a, address: 10.0.0.300}\nworld: a\n' > "$WORK/h1.yaml"
printf 'hosts:\n  - {name: a, address: 10.0.0.1}\nworld: a\nrobots: {0: a}\n' > "$WORK/h2.yaml"
printf 'robots: {count: 112}\n' > "$WORK/big.yaml"
set +e
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/h1.yaml" --domain "$ERC_DOMAIN" > "$WORK/h1" 2>&1; rh1=$?
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/h2.yaml" --domain "$ERC_DOMAIN" > "$WORK/h2" 2>&1; rh2=$?
"$LAUNCH" "$WORK/big.yaml" --domain "$ERC_DOMAIN" > "$WORK/h3" 2>&1; rh3=$?
"$ERC_BUILD/bin/erc-monitor" --host a --once --timeout 1 --domain "$ERC_DOMAIN" > "$WORK/h4" 2>&1; rh4=$?
set -e
cat "$WORK/h1" "$WORK/h2" "$WORK/h3" "$WORK/h4"
[ $rh1 -eq 2 ] && [ $rh2 -eq 2 ] && [ $rh3 -eq 2 ] && [ $rh4 -eq 2 ] || fail "hosts: exit codes $rh1 $rh2 $rh3 $rh4, expected 2 2 2 2"
grep -qx "erc-launch: error: $WORK/h1.yaml:2: hosts\[0\].address: expected a unicast IPv4 address, found \"10.0.0.300\"" "$WORK/h1" \
  || fail "hosts address message"
grep -qx "erc-launch: error: $WORK/h2.yaml:4: robots: expected a host for every robot of scenario paper-pentagon, found none for robot 1" \
  "$WORK/h2" || fail "hosts placement message"
grep -q "big.yaml: 112 robots on one address: a DDS domain has room for 120 participants per address" "$WORK/h3" || fail "too many robots message"
grep -qx "erc-monitor: error: --host a needs --hosts FILE" "$WORK/h4" || fail "monitor --host message"
# Cutting off a host that is not a network namespace would cut this machine off: refused.
printf 'hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: b, address: 10.0.0.2}\nworld: a\n' > "$WORK/h5.yaml"
set +e
"$FAULT" --hosts "$WORK/h5.yaml" --host a --domain "$ERC_DOMAIN" cut-host b > "$WORK/h5" 2>&1; rh5=$?
set -e
cat "$WORK/h5"
[ $rh5 -eq 2 ] || fail "cut-host of a local host: exit code $rh5, expected 2"
grep -qx "erc-fault: error: host b: only a network-namespace host can be cut off (the rules would cut this machine off)" "$WORK/h5" \
  || fail "cut-host local host message"
# A second swarm on a domain whose ports are taken: refused, naming the ports.
port=$((7400 + 250 * ERC_DOMAIN + 10 + 2 * 3))  # robot 2's (slot 3)
"$PY" -c 'import socket,sys,time; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", int(sys.argv[1]))); time.sleep(30)' "$port" &
holder=$!
sleep 0.5
set +e
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --domain "$ERC_DOMAIN" > "$WORK/p1" 2>&1; rp=$?
set -e
kill $holder
cat "$WORK/p1"
[ $rp -eq 2 ] || fail "taken ports: exit code $rp, expected 2"
grep -qx "erc-launch: error: DDS domain $ERC_DOMAIN: the UDP ports of robot 2 ($port-$((port + 1))) are taken on this host: does another swarm run on this domain? choose another --domain" \
  "$WORK/p1" || fail "taken ports message"
# A record directory that cannot be made, a summary where nothing can be written, a profiles
# file that does not exist: one line each, before anything starts.
touch "$WORK/a-file"
set +e
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --record "$WORK/a-file/run" --domain "$ERC_DOMAIN" > "$WORK/e1" 2>&1; e1=$?
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --summary "$WORK/a-file/s.json" --domain "$ERC_DOMAIN" > "$WORK/e2" 2>&1; e2=$?
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --dds-profiles "$WORK/none.xml" --domain "$ERC_DOMAIN" > "$WORK/e3" 2>&1; e3=$?
"$ERC_BUILD/bin/erc-agent" "$SCEN/safe-pentagon.yaml" --id 1 --dds-profiles "$WORK/none.xml" --domain "$ERC_DOMAIN" > "$WORK/e4" 2>&1; e4=$?
set -e
cat "$WORK/e1" "$WORK/e2" "$WORK/e3" "$WORK/e4"
[ "$e1 $e2 $e3 $e4" = "2 2 2 2" ] || fail "environment: exit codes $e1 $e2 $e3 $e4, expected 2 2 2 2"
grep -qx "erc-launch: error: --record $WORK/a-file/run: cannot create the directory: Not a directory" "$WORK/e1" ||
  fail "unwritable record directory message"
grep -qx "erc-launch: error: --summary $WORK/a-file: cannot create the directory: Not a directory" "$WORK/e2" ||
  fail "unwritable summary message"
grep -q -- "--dds-profiles: File does not exist: $WORK/none.xml" "$WORK/e3" || fail "missing profiles message (launcher)"
grep -q -- "--dds-profiles: File does not exist: $WORK/none.xml" "$WORK/e4" || fail "missing profiles message (agent)"
# A secure swarm's directory that lacks files, lacks a robot's certificate, or goes with the
# discovery servers: one line each, before anything starts.
mkdir -p "$WORK/no-certs"
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$SCEN/safe-pentagon.yaml" "$WORK/certs" > /dev/null ||
  fail "make-certs.sh failed"
set +e
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --secure "$WORK/no-certs" --domain "$ERC_DOMAIN" > "$WORK/s1" 2>&1; s1=$?
"$LAUNCH" "$SCEN/open-10.yaml" --secure "$WORK/certs" --domain "$ERC_DOMAIN" > "$WORK/s2" 2>&1; s2=$?
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --secure "$WORK/certs" --discovery server --domain "$ERC_DOMAIN" > "$WORK/s3" 2>&1; s3=$?
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$SCEN/safe-pentagon.yaml" "$WORK/certs" > "$WORK/s4" 2>&1; s4=$?
set -e
cat "$WORK/s1" "$WORK/s2" "$WORK/s3" "$WORK/s4"
[ "$s1 $s2 $s3 $s4" = "2 2 2 2" ] || fail "secure: exit codes $s1 $s2 $s3 $s4, expected 2 2 2 2"
grep -qx "erc-launch: error: $WORK/no-certs/ca.pem: no such file (the certificate authority); make the swarm's files with deploy/security/make-certs.sh" \
  "$WORK/s1" || fail "secure: missing files message"
grep -qx "erc-launch: error: $WORK/certs/members/robot_5.pem: no such file (robot_5's certificate); make the swarm's files with deploy/security/make-certs.sh" \
  "$WORK/s2" || fail "secure: missing robot message"
grep -q "a secure swarm runs with simple discovery only" "$WORK/s3" || fail "secure: discovery servers message"
# make-certs.sh does not overwrite a swarm's CA unasked.
grep -q "already holds a swarm's certificate authority; --force replaces every file" "$WORK/s4" || fail "make-certs.sh overwrite message"
assert_no_leftovers
echo PASS
