#!/usr/bin/env bash
# How long a swarm spread over ssh hosts takes to start, against the same swarm on one host. The
# hosts are network namespaces on a bridge of their own (no link to the machine's interfaces),
# each running OpenSSH's sshd with its default limits; the launcher and the world run on host
# base, the robots are spread over the ssh hosts (25 each for open-100 on 4 hosts). Each run is
# cut short after a second of simulated time (lockstep): what is measured is the start. Prints,
# per run, the launcher's wall time from launch to exit and the world's own start-up time (its
# summary's "start-up": until every robot has been heard), then the medians. Needs root,
# iproute2, ssh and sshd (deploy/install-deps.sh test).
# Usage: tools/bench/ssh_hosts_start.sh [RUNS=3] [HOSTS=4] [SCENARIO=deploy/scenarios/open-100.yaml]
#        (build first)
source "$(dirname "$0")/lib.sh"
case ${1:-} in -h | --help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
runs=${1:-3} host_count=${2:-4} scenario=${3:-$top/deploy/scenarios/open-100.yaml}
[ "$(id -u)" -eq 0 ] || { echo "ssh_hosts_start.sh: needs root (network namespaces)" >&2; exit 2; }
for tool in ip ssh ssh-keygen sshd unshare; do
  command -v "$tool" > /dev/null || { echo "ssh_hosts_start.sh: needs $tool (deploy/install-deps.sh test)" >&2; exit 2; }
done
# A mount namespace of its own: root's home overlaid for the key and client settings.
if [ -z "${ERC_BENCH_MOUNTS:-}" ]; then
  export ERC_BENCH_MOUNTS=1
  exec unshare -m --propagation private bash "$0" "$@"
fi
source "$top/tools/netns/hosts.sh"
tag=erb$$
work=$(mktemp -d /tmp/erc-bench-XXXXXX)
trap 'netns_hosts_down "$tag" $((host_count + 1)); rm -rf "$work"' EXIT
netns_hosts_up "$tag" $((host_count + 1)) 10.253.0
user=$(id -un)
ssh_client_home "$work" > /dev/null
ssh-keygen -q -t ed25519 -N '' -f "$work/host_key"
mkdir -p /run/sshd
for i in $(seq "$host_count"); do
  ip netns exec "${tag}h$i" "$(command -v sshd)" -D -e -f /dev/null -h "$work/host_key" -o ListenAddress="10.253.0.$((i + 1)):22" \
    -o PidFile="$work/sshd$i.pid" 2> "$work/sshd$i.log" &
  disown  # killed with its namespace at the end
done
{
  echo "hosts:"
  echo "  - {name: base, address: 10.253.0.1, run: local}"
  for i in $(seq "$host_count"); do echo "  - {name: h$i, address: 10.253.0.$((i + 1)), run: {ssh: $user@10.253.0.$((i + 1))}}"; done
  echo "world: base"
  echo "robots: {spread: [$(seq -s, -f 'h%g' "$host_count" | sed 's/,/, /g')]}"
} > "$work/hosts.yaml"
for i in $(seq "$host_count"); do
  for _ in $(seq 50); do ip netns exec "${tag}h0" ssh -o BatchMode=yes "$user@10.253.0.$((i + 1))" true 2> /dev/null && break; sleep 0.1; done
done
on_base() { ip netns exec "${tag}h0" "$@"; }
# one CASE: a run; prints "CASE RUN LAUNCH_TO_EXIT_S START_UP_S OUTCOME".
one() {
  local args=() t0 t1 out=$work/$1-$2.out
  [ "$1" = ssh ] && args=(--hosts "$work/hosts.yaml")
  t0=$(date +%s.%N)
  on_base "$build/bin/erc-launch" "$scenario" "${args[@]}" --set time.limit_s=1 --domain 170 --quiet > "$out" 2>&1 || true
  t1=$(date +%s.%N)
  local startup outcome
  startup=$(sed -n 's/.*wall time .*(\([0-9.]*\) s start-up).*/\1/p' "$out")
  outcome=$(awk '/^  outcome/ { print $2 }' "$out")
  echo "$1 $2 $(echo "$t1 - $t0" | bc) ${startup:-none} ${outcome:-none}"
}
echo "scenario $(basename "$scenario"), $host_count ssh hosts (OpenSSH, default limits), $runs runs each"
printf '%-8s %4s %16s %12s %s\n' case run launch-to-exit start-up outcome
results=$work/results
for r in $(seq "$runs"); do
  for c in one-host ssh; do one "$c" "$r" | tee -a "$results" | awk '{ printf "%-8s %4s %14.2f s %10s s %s\n", $1, $2, $3, $4, $5 }'; done
done
for c in one-host ssh; do
  exits=$(awk -v c="$c" '$1 == c { print $3 }' "$results" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  starts=$(awk -v c="$c" '$1 == c { print $4 }' "$results" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  printf 'median %-8s launch to exit %.2f s, start-up %s s\n' "$c" "$exits" "$starts"
done
