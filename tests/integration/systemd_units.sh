#!/usr/bin/env bash
# The systemd unit templates of deploy/systemd: systemd-analyze verify finds nothing wrong in
# them (and does find a broken copy), and the command lines they give, with the instance name
# and /etc/erc/swarm.env filled in, run a swarm on this host to success (with the discovery
# servers, the units' option that needs most of them).
source "$(dirname "$0")/lib.sh"
isolate "$@"
command -v systemd-analyze > /dev/null || { echo "SKIP: no systemd-analyze"; exit 77; }
units=$ERC_TOP/deploy/systemd
# The programs as built instead of installed.
to_build() {
  sed -e "s#/usr/local/bin/erc-agent#$ERC_BUILD/bin/erc-agent#" -e "s#/usr/local/bin/erc-world#$ERC_BUILD/bin/erc-world#" \
    -e "s#/usr/local/bin/erc-discovery#$ERC_BUILD/bin/erc-discovery#" "$1"
}
to_build "$units/erc-agent@.service" > "$WORK/erc-agent@2.service"
to_build "$units/erc-world.service" > "$WORK/erc-world.service"
to_build "$units/erc-discovery@.service" > "$WORK/erc-discovery@0.service"
systemd-analyze verify "$WORK/erc-agent@2.service" "$WORK/erc-world.service" "$WORK/erc-discovery@0.service" > "$WORK/verify" 2>&1 || true
cat "$WORK/verify"
[ ! -s "$WORK/verify" ] || fail "systemd-analyze verify found problems in the units"
sed 's/^Type=exec/Type=bogus/' "$WORK/erc-world.service" > "$WORK/broken.service"
systemd-analyze verify "$WORK/broken.service" > "$WORK/verify-broken" 2>&1 || true
[ -s "$WORK/verify-broken" ] || fail "systemd-analyze verify says nothing about a broken unit: the check proves nothing"

# The swarm the units start, on one host.
printf 'hosts:\n  - {name: here, address: 127.0.0.1, run: local}\nworld: here\n' > "$WORK/hosts.yaml"
grep -v '^#' "$units/swarm.env.example" | sed -e "s#^ERC_SCENARIO=.*#ERC_SCENARIO=$SCEN/safe-pentagon.yaml#" \
  -e "s#^ERC_HOSTS=.*#ERC_HOSTS=$WORK/hosts.yaml#" -e "s#^ERC_DOMAIN=.*#ERC_DOMAIN=$ERC_DOMAIN#" \
  -e "s#^ERC_DISCOVERY=.*#ERC_DISCOVERY=server#" > "$WORK/swarm.env"
for key in ERC_SCENARIO ERC_HOSTS ERC_DOMAIN ERC_DISCOVERY; do
  grep -q "^$key=" "$WORK/swarm.env" || fail "swarm.env.example does not name $key"
done
set -a
source "$WORK/swarm.env"
set +a
# exec_start UNIT INSTANCE: the unit's ExecStart with %i and ${VAR} filled in, as systemd would.
exec_start() {
  grep '^ExecStart=' "$1" | sed -e 's/^ExecStart=//' -e "s/%i/$2/g" -e "s#\${ERC_SCENARIO}#$ERC_SCENARIO#g" \
    -e "s#\${ERC_HOSTS}#$ERC_HOSTS#g" -e "s#\${ERC_DOMAIN}#$ERC_DOMAIN#g" -e "s#\${ERC_DISCOVERY}#$ERC_DISCOVERY#g"
}
servers=()
for index in 0 1; do
  $(exec_start "$WORK/erc-discovery@0.service" $index) > "$WORK/discovery-$index.out" 2>&1 &
  servers+=($!)
done
world_cmd=$(exec_start "$WORK/erc-world.service" "")
world_cmd=${world_cmd//\/var\/lib\/erc\/last-run/$WORK\/last-run}
$world_cmd > "$WORK/world.out" 2>&1 &
world=$!
for id in 0 1 2 3 4; do
  $(exec_start "$WORK/erc-agent@2.service" $id) > "$WORK/agent-$id.out" 2>&1 &
done
rc=0
wait $world || rc=$?
for pid in $(jobs -p); do
  [[ " ${servers[*]} " == *" $pid "* ]] || wait "$pid" || true
done
kill -INT "${servers[@]}"
wait
cat "$WORK/world.out"
grep -q "discovery server 1 of DDS domain $ERC_DOMAIN listening" "$WORK/discovery-1.out" || fail "server 1 did not run"
[ "$rc" -eq 0 ] || fail "the world the units start exited with $rc"
[ "$(json "$WORK/last-run/summary.json" outcome)" = success ] || fail "outcome $(json "$WORK/last-run/summary.json" outcome)"
assert_no_leftovers
echo PASS
