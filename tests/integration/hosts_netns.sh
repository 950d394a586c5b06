#!/usr/bin/env bash
# A swarm on three hosts: three network namespaces of this test's own, joined by a bridge in a
# fourth one that has no other link (nothing can leave the machine). erc-launch --hosts runs the
# world on one and spreads the five agents over the other two; the lockstep recording equals the
# single-host one byte for byte, the agents' traffic crossed the bridge, and nothing is left
# running in any namespace; so does a secure swarm's; a monitor attaches from one of the hosts; an ssh host (through a
# stand-in) and an unreachable host, in a network namespace and over ssh. Needs root (ip netns); skipped without it.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/three_hosts.sh"
rx() { ip netns exec "${hosts[$1]}" cat "/sys/class/net/${tag}v$1/statistics/rx_packets"; }
before=("$(rx 0)" "$(rx 1)" "$(rx 2)")
# The single-host run, on the loopback of one namespace.
ip netns exec "${hosts[0]}" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --domain "$ERC_DOMAIN" --record "$WORK/one" --quiet > "$WORK/one.out" 2>&1 ||
  [ $? -eq 1 ] || { cat "$WORK/one.out"; fail "the single-host run exited badly"; }
rc=$(status_of "$WORK/multi.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/hosts.yaml" --domain "$ERC_DOMAIN" --record "$WORK/multi" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the three-host run exited with $rc"
after=("$(rx 0)" "$(rx 1)" "$(rx 2)")
rows=$(wc -l < "$WORK/one/steps.csv")
[ "$rows" -gt 100 ] || fail "only $rows rows recorded"
cmp "$WORK/one/steps.csv" "$WORK/multi/steps.csv" || fail "the three-host recording differs from the single-host one"
cmp "$WORK/one/metrics.csv" "$WORK/multi/metrics.csv" || fail "the three-host metrics differ from the single-host ones"
for i in 0 1 2; do
  got=$((after[i] - before[i]))
  echo "host $i received $got packets over the bridge"
  [ "$got" -gt 1000 ] || fail "host $i received only $got packets: its processes did not talk across hosts"
done
assert_hosts_empty "after the run"
echo "three hosts: $rows step rows identical to the single-host run"
# With the discovery servers (server 0 on the world's host, its backup on host left).
rc=$(status_of "$WORK/server.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/hosts.yaml" --discovery server --domain "$ERC_DOMAIN" --record "$WORK/server" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the three-host run with the discovery servers exited with $rc"
grep -q "discovery server 0 of DDS domain $ERC_DOMAIN listening on 10.252.0.1:" "$WORK/server.out" || fail "server 0 not on the world's host"
grep -q "discovery server 1 of DDS domain $ERC_DOMAIN listening on 10.252.0.2:" "$WORK/server.out" || fail "server 1 not on host left"
cmp "$WORK/one/steps.csv" "$WORK/server/steps.csv" || fail "the three-host recording with the discovery servers differs"
assert_hosts_empty "after the run with the discovery servers"
echo "three hosts, discovery servers: identical again"
# A secure swarm on the three hosts (the namespaces share the certificates' directory).
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$SCEN/paper-pentagon.yaml" "$WORK/certs" > /dev/null || fail "make-certs.sh failed"
rc=$(status_of "$WORK/secure.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/hosts.yaml" --secure "$WORK/certs" --domain "$ERC_DOMAIN" --record "$WORK/secure" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the secure three-host run exited with $rc"
cmp "$WORK/one/steps.csv" "$WORK/secure/steps.csv" || fail "the secure three-host recording differs"
assert_hosts_empty "after the secure run"
echo "three hosts, secure: identical again"
# The ssh access, through a stand-in for ssh that takes the same arguments (options, the
# destination, "--", the remote shell command) and runs the command in host right's namespace:
# the quoting, one connection for the whole host, and the clean-up.
mkdir -p "$WORK/bin"
cat > "$WORK/bin/ssh" << EOF
#!/usr/bin/env bash
while [ "\$1" = -o ]; do shift 2; done
[ "\$1" != nobody@unreachable ] || { echo "ssh: connect to host unreachable port 22: No route to host" >&2; exit 255; }
echo "\$1" >> "$WORK/ssh-destinations"
echo "\$3" >> "$WORK/ssh-commands"
[ "\$2" = -- ] || exit 255
exec ip netns exec ${hosts[2]} sh -c "\$3"
EOF
chmod +x "$WORK/bin/ssh"
sed "s/run: {netns: ${hosts[2]}}/run: {ssh: robot@10.252.0.3}/" "$WORK/hosts.yaml" > "$WORK/ssh-hosts.yaml"
rc=$(PATH="$WORK/bin:$PATH" status_of "$WORK/ssh.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/ssh-hosts.yaml" --domain "$ERC_DOMAIN" --record "$WORK/ssh" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with an ssh host exited with $rc"
cmp "$WORK/one/steps.csv" "$WORK/ssh/steps.csv" || fail "the run with an ssh host differs from the single-host one"
grep -qx "robot@10.252.0.3" "$WORK/ssh-destinations" || fail "ssh was not asked for the host's destination"
# One connection for everything of that host: the launcher's part there (erc-launch --host-part).
[ "$(wc -l < "$WORK/ssh-commands")" -eq 1 ] || fail "more than one ssh connection to the host: $(cat "$WORK/ssh-commands")"
copied_to=$(grep -o "^exec '$LAUNCH' '--host-part' '/tmp/erc-launch-[A-Za-z0-9]*'\$" "$WORK/ssh-commands" | grep -o "/tmp/erc-launch-[A-Za-z0-9]*")
[ -n "$copied_to" ] || fail "the host's part was not started with the run's directory: $(cat "$WORK/ssh-commands")"
[ ! -e "$copied_to" ] || fail "$copied_to was left behind"
echo "an ssh host (through the stand-in): the same recording"
# A monitor attaches from one of the hosts (a tool's port slot on that host's address), sees all
# five robots, and Ctrl-C to the launcher stops everything on every host.
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/hosts.yaml" --domain "$ERC_DOMAIN" --pace 1 --quiet > "$WORK/paced.out" 2>&1 &
launcher=$!
ip netns exec "${hosts[2]}" "$ERC_BUILD/bin/erc-monitor" --hosts "$WORK/hosts.yaml" --host right --domain "$ERC_DOMAIN" \
  --once --timeout 20 > "$WORK/once.json" || fail "the monitor on host right exited $?"
kill -INT $launcher
rc=0
wait $launcher || rc=$?
[ "$rc" -eq 130 ] || { cat "$WORK/paced.out"; fail "the interrupted three-host run exited with $rc, expected 130"; }
"$PY" -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["robots_alive"] == 5, s["robots_alive"]' "$WORK/once.json" ||
  fail "the monitor on host right did not see the five robots"
assert_hosts_empty "after Ctrl-C"
echo "a monitor on host right saw the five robots; Ctrl-C stopped every host's processes"
# A host that cannot be reached is an error before anything starts.
sed "s/run: {netns: ${hosts[2]}}/run: {netns: ${tag}gone}/" "$WORK/hosts.yaml" > "$WORK/bad-hosts.yaml"
rc=$(status_of "$WORK/bad.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/bad-hosts.yaml" --domain "$ERC_DOMAIN" --quiet)
[ "$rc" -eq 2 ] || fail "an unreachable host gave exit code $rc, expected 2"
grep -q "host right (network namespace ${tag}gone): cannot run a command there" "$WORK/bad.out" ||
  fail "the error does not name the unreachable host"
for ns in "${hosts[@]}"; do [ -z "$(ip netns pids "$ns")" ] || fail "something started in $ns for an unreachable host"; done
# So is an ssh host that cannot be reached: ssh's own words, then the launcher's.
sed "s/run: {ssh: robot@10.252.0.3}/run: {ssh: nobody@unreachable}/" "$WORK/ssh-hosts.yaml" > "$WORK/bad-ssh.yaml"
rc=$(PATH="$WORK/bin:$PATH" status_of "$WORK/bad-ssh.out" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/bad-ssh.yaml" --domain "$ERC_DOMAIN" --quiet)
[ "$rc" -eq 2 ] || fail "an unreachable ssh host gave exit code $rc, expected 2"
grep -q "No route to host" "$WORK/bad-ssh.out" || fail "ssh's own error was not shown"
grep -q "host right (ssh nobody@unreachable): no connection (ssh exited with code 255)" "$WORK/bad-ssh.out" ||
  fail "the error does not name the unreachable ssh host"
for ns in "${hosts[@]}"; do [ -z "$(ip netns pids "$ns")" ] || fail "something started in $ns for an unreachable ssh host"; done
echo PASS
