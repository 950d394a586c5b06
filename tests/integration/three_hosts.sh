# Shared by the tests of swarms on several hosts: three network namespaces of the calling test's
# own (hosts base, left and right at 10.252.0.1-3), joined by a bridge in a fourth one that has no
# other link, so nothing can leave the machine; "$WORK/hosts.yaml" places the world on base and
# spreads the robots over left and right. Everything is removed when the test exits. Needs root
# (ip netns): skips the test without it. Source after lib.sh.
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
tag=erc$$
bridge_ns=${tag}br
hosts=("${tag}h0" "${tag}h1" "${tag}h2")
cleanup() {
  for ns in "${hosts[@]}" "$bridge_ns"; do
    pids=$(ip netns pids "$ns" 2> /dev/null || true)
    [ -z "$pids" ] || kill -9 $pids 2> /dev/null || true
    ip netns del "$ns" 2> /dev/null || true
  done
  rm -rf "$WORK"
}
trap cleanup EXIT
# assert_hosts_empty WHEN: no process is left in any host's namespace.
assert_hosts_empty() {
  sleep 0.3
  local ns left
  for ns in "${hosts[@]}"; do
    left=$(ip netns pids "$ns")
    [ -z "$left" ] || fail "processes left in $ns $1: $(ps -o pid=,args= -p $left)"
  done
}
ip netns add "$bridge_ns"
ip netns exec "$bridge_ns" ip link add br0 type bridge
ip netns exec "$bridge_ns" ip link set br0 up
for i in 0 1 2; do
  ns=${hosts[$i]}
  ip netns add "$ns"
  ip link add "${tag}v$i" type veth peer name "${tag}p$i"
  ip link set "${tag}v$i" netns "$ns"
  ip link set "${tag}p$i" netns "$bridge_ns"
  ip netns exec "$bridge_ns" ip link set "${tag}p$i" master br0
  ip netns exec "$bridge_ns" ip link set "${tag}p$i" up
  ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  ip netns exec "$ns" ip link set lo up
  ip netns exec "$ns" ip addr add "10.252.0.$((i + 1))/24" dev "${tag}v$i"
  ip netns exec "$ns" ip link set "${tag}v$i" up
done

cat > "$WORK/hosts.yaml" << EOF
hosts:
  - {name: base, address: 10.252.0.1, run: {netns: ${hosts[0]}}}
  - {name: left, address: 10.252.0.2, run: {netns: ${hosts[1]}}}
  - {name: right, address: 10.252.0.3, run: {netns: ${hosts[2]}}}
world: base
robots: {spread: [left, right]}
EOF
