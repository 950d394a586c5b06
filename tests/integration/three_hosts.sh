# Shared by the tests of swarms on several hosts: three network namespaces of the calling test's
# own (hosts base, left and right at 10.252.0.1-3), joined by a bridge in a fourth one that has no
# other link, so nothing can leave the machine; "$WORK/hosts.yaml" places the world on base and
# spreads the robots over left and right. Everything is removed when the test exits. Needs root
# (ip netns): skips the test without it. Source after lib.sh.
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
source "$ERC_TOP/tools/netns/hosts.sh"
tag=erc$$
hosts=("${tag}h0" "${tag}h1" "${tag}h2")
cleanup() {
  netns_hosts_down "$tag" 3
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
netns_hosts_up "$tag" 3 10.252.0

cat > "$WORK/hosts.yaml" << EOF
hosts:
  - {name: base, address: 10.252.0.1, run: {netns: ${hosts[0]}}}
  - {name: left, address: 10.252.0.2, run: {netns: ${hosts[1]}}}
  - {name: right, address: 10.252.0.3, run: {netns: ${hosts[2]}}}
world: base
robots: {spread: [left, right]}
EOF
