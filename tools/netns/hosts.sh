# Hosts made of network namespaces, for the tests and benchmarks of swarms on several hosts.
# Source it; needs root and iproute2.
#
#   netns_hosts_up TAG COUNT SUBNET   namespaces TAGh0 .. TAGh<COUNT-1> at SUBNET.1 .. SUBNET.COUNT
#                                     (/24), IPv6 off, joined by a bridge in namespace TAGbr that
#                                     has no other link, so nothing can leave the machine
#   netns_hosts_down TAG COUNT        kills what runs in them and removes them
#   ssh_client_home WORK              (in a mount namespace of the caller's own) the user's home
#                                     overlaid, with a key pair made in WORK that it accepts and
#                                     client settings for hosts made here; prints the home
netns_hosts_up() {
  local tag=$1 count=$2 subnet=$3 i ns
  ip netns add "${tag}br"
  ip netns exec "${tag}br" ip link add br0 type bridge
  ip netns exec "${tag}br" ip link set br0 up
  for i in $(seq 0 $((count - 1))); do
    ns=${tag}h$i
    ip netns add "$ns"
    ip link add "${tag}v$i" type veth peer name "${tag}p$i"
    ip link set "${tag}v$i" netns "$ns"
    ip link set "${tag}p$i" netns "${tag}br"
    ip netns exec "${tag}br" ip link set "${tag}p$i" master br0
    ip netns exec "${tag}br" ip link set "${tag}p$i" up
    ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
    ip netns exec "$ns" ip link set lo up
    ip netns exec "$ns" ip addr add "$subnet.$((i + 1))/24" dev "${tag}v$i"
    ip netns exec "$ns" ip link set "${tag}v$i" up
  done
}

netns_hosts_down() {
  local tag=$1 count=$2 ns pids
  for ns in $(seq -f "${tag}h%g" 0 $((count - 1))) "${tag}br"; do
    pids=$(ip netns pids "$ns" 2> /dev/null || true)
    [ -z "$pids" ] || kill -9 $pids 2> /dev/null || true
    ip netns del "$ns" 2> /dev/null || true
  done
}

ssh_client_home() {
  local work=$1 user home
  user=$(id -un)
  # ssh finds its keys and settings in the home directory of the password database, not $HOME.
  home=$(getent passwd "$user" | cut -d: -f6)
  mkdir -p "$work/home-upper" "$work/home-work"
  mount -t overlay overlay -o "lowerdir=$home,upperdir=$work/home-upper,workdir=$work/home-work" "$home"
  mkdir -p -m 700 "$home/.ssh"
  ssh-keygen -q -t ed25519 -N '' -f "$work/id_ed25519"
  cp "$work/id_ed25519.pub" "$home/.ssh/authorized_keys"
  printf 'IdentityFile %s\nIdentitiesOnly yes\nStrictHostKeyChecking no\nUserKnownHostsFile /dev/null\nLogLevel ERROR\n' \
    "$work/id_ed25519" > "$home/.ssh/config"
  echo "$home"
}
