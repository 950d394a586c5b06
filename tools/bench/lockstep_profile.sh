#!/usr/bin/env bash
# Benchmark (not a test): where a lockstep step's time goes, read off the wire. Runs SCENARIO as
# 1 erc-world + N erc-agent processes in a network namespace of its own (only loopback), captures
# its DDS datagrams with tcpdump and splits every step into the world's sending, each robot's
# answer to its sensors, each robot's command after its last peer state, and the world's next
# step (tools/bench/lockstep_profile.py). Needs root (the namespace) and tcpdump.
# Usage: tools/bench/lockstep_profile.sh [SCENARIO] [--chain]   (build first; default:
#        safe-pentagon, the simultaneous update; with the sequential one the phases overlap, and
#        --chain splits a step into the links of its chain through the robots instead)
source "$(dirname "$0")/lib.sh"
scenario=$top/deploy/scenarios/safe-pentagon.yaml chain=()
for arg in "$@"; do
  case $arg in
    --chain) chain=(--chain) ;;
    -h | --help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) scenario=$arg ;;
  esac
done
domain=${ERC_DOMAIN:-91}
command -v tcpdump > /dev/null || { echo "lockstep_profile.sh: needs tcpdump" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "lockstep_profile.sh: needs root (a network namespace of its own)" >&2; exit 2; }
if [ -z "${ERC_PROFILE_ISOLATED:-}" ]; then
  export ERC_PROFILE_ISOLATED=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
fi
work_dir 'kill "${capture:-}" 2> /dev/null || true'
base=$((7400 + 250 * domain))
tcpdump -i lo -w "$work/run.pcap" -U "udp portrange $base-$((base + 249))" 2> "$work/tcpdump.err" &
capture=$!
sleep 0.5
"$build/bin/erc-launch" "$scenario" --domain "$domain" --summary "$work/s.json" --quiet > /dev/null || [ $? -eq 1 ]
sleep 0.3
kill -INT "$capture"
wait "$capture" || true
"$py" - "$work/s.json" "$(basename "$scenario")" << 'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]}: {s['steps']} steps, {s['wall_time_s']:.3f} s in the world ({s['wall_time_s'] / s['steps'] * 1e3:.2f} ms a step)")
PYEOF
"$py" "$top/tools/bench/lockstep_profile.py" "$work/run.pcap" "$domain" ${chain[@]+"${chain[@]}"}
