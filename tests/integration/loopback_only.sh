#!/usr/bin/env bash
# No DDS traffic leaves 127.0.0.1. The swarm runs in a network namespace that, besides loopback,
# has a link to a second namespace (with a default route and a multicast route through it, so a
# leak has somewhere to go); the second namespace counts what arrives. Both are this test's own
# and are removed afterwards. Needs root (ip netns); skipped without it.
source "$(dirname "$0")/lib.sh"
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
tag=erc$$
a=${tag}a b=${tag}b
cleanup() { ip netns del "$a" 2> /dev/null || true; ip netns del "$b" 2> /dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT
ip netns add "$a"
ip netns add "$b"
ip link add "${tag}0" type veth peer name "${tag}1"
ip link set "${tag}0" netns "$a"
ip link set "${tag}1" netns "$b"
for ns in "$a" "$b"; do
  ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  ip netns exec "$ns" ip link set lo up
done
ip netns exec "$a" ip addr add 10.251.0.1/24 dev "${tag}0"
ip netns exec "$b" ip addr add 10.251.0.2/24 dev "${tag}1"
ip netns exec "$a" ip link set "${tag}0" up
ip netns exec "$b" ip link set "${tag}1" up
ip netns exec "$a" ip route add default via 10.251.0.2
ip netns exec "$a" ip route add 224.0.0.0/4 dev "${tag}0"
sleep 0.5
rx() { ip netns exec "$b" cat "/sys/class/net/${tag}1/statistics/rx_packets"; }
before=$(rx)
ip netns exec "$a" "$LAUNCH" "$SCEN/forest-pentagon.yaml" --domain "$ERC_DOMAIN" --summary "$WORK/s.json" --quiet > "$WORK/out" || true
after=$(rx)
cat "$WORK/out"
[ "$(json "$WORK/s.json" outcome)" = success ] || fail "the swarm did not run: $(json "$WORK/s.json" outcome)"
echo "packets that reached the other namespace during the run: $((after - before))"
[ "$after" -eq "$before" ] || fail "$((after - before)) packets left the loopback interface"
echo PASS
