#!/usr/bin/env bash
# Benchmark (not a test): a swarm larger than one address holds (111 robots), on this one
# machine: the open-field swarm of N robots (tools/bench/open_field.py) spread evenly over HOSTS
# network namespaces of this machine (tools/netns/hosts.sh: one address each, on a bridge of their
# own), the world on the first, lockstep, cut after --seconds of simulated time. Per run: launch
# to exit, the world's start-up (until every robot has been heard), steps and times real time
# after the start-up, the outcome. Needs root (network namespaces).
# Usage: tools/bench/addresses_scale.sh [N=200] [HOSTS=2] [--runs 2] [--seconds 10]
#          [--startup-timeout 120] [--set KEY=VALUE ...]   (build first)
# e.g. tools/bench/addresses_scale.sh 200 2 --set sensing.comm_range_m=3
source "$(dirname "$0")/lib.sh"
positional=() runs=2 seconds=10 startup=120 sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --startup-timeout) startup=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "addresses_scale.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) positional+=("$1"); shift ;;
  esac
done
robots=${positional[0]:-200} host_count=${positional[1]:-2}
[ "$(id -u)" -eq 0 ] || { echo "addresses_scale.sh: needs root (network namespaces)" >&2; exit 2; }
source "$top/tools/netns/hosts.sh"
tag=eas$$
work_dir "netns_hosts_down $tag $host_count"
netns_hosts_up "$tag" "$host_count" 10.254.0
"$py" "$top/tools/bench/open_field.py" "$robots" > "$work/open-$robots.yaml"
{
  echo "hosts:"
  for i in $(seq 0 $((host_count - 1))); do echo "  - {name: h$i, address: 10.254.0.$((i + 1)), run: {netns: ${tag}h$i}}"; done
  echo "world: h0"
  echo "robots: spread"
} > "$work/hosts.yaml"
echo "open-$robots over $host_count addresses of this machine, lockstep, ${seconds} s simulated, ${sets[*]:-no --set}"
printf '%4s %16s %10s %8s %10s %s\n' run launch-to-exit start-up steps "x real" outcome
for r in $(seq "$runs"); do
  t0=$(date +%s.%N)
  "$build/bin/erc-launch" "$work/open-$robots.yaml" --hosts "$work/hosts.yaml" --set time.limit_s="$seconds" \
    --set run.startup_timeout_s="$startup" "${sets[@]}" --domain 171 --quiet > "$work/out" 2>&1 || true
  t1=$(date +%s.%N)
  # "wall time  W s (S s start-up)": the run after its start-up took W - S for the simulated time.
  read -r wall startup_s < <(sed -n 's/.*wall time *\([0-9.]*\) s (\([0-9.]*\) s start-up).*/\1 \2/p' "$work/out")
  steps=$(awk '/^  steps/ { print $2 }' "$work/out")
  simulated=$(awk '/^  travel time/ { print $3 }' "$work/out")
  outcome=$(awk '/^  outcome/ { print $2 }' "$work/out")
  factor=$(awk -v w="${wall:-0}" -v s="${startup_s:-0}" -v t="${simulated:-0}" 'BEGIN { d = w - s; printf "%.2f", (d > 0 ? t / d : 0) }')
  printf '%4s %14.2f s %8s s %8s %10s %s\n' "$r" "$(echo "$t1 - $t0" | bc)" "${startup_s:-none}" "${steps:-0}" "$factor" "${outcome:-none}"
done
