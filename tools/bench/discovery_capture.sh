#!/usr/bin/env bash
# Benchmark (not a test): what an open-field swarm sends while it starts. Runs deploy/scenarios/
# open-N.yaml as 1 erc-world + N erc-agent processes in a network namespace of its own (only
# loopback), captures WINDOW seconds of its datagrams from AFTER seconds after the launch with
# tcpdump, and counts the submessages by kind, endpoint, sender and receiving port
# (tools/bench/discovery_capture.py). The run is bounded by its start-up timeout (60 s) and a
# 10 s limit once started. Needs root (the namespace) and tcpdump.
# Usage: tools/bench/discovery_capture.sh [--robots 50] [--discovery auto|simple|server|single-server]
#          [--clock lockstep|realtime] [--after 5] [--window 3] [--domain 92] [--set KEY=VALUE ...]
#          (build first; --set goes to erc-launch)
source "$(dirname "$0")/lib.sh"
robots=50 discovery=auto clock=lockstep after=5 window=3 domain=92 sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --robots) robots=$2; shift 2 ;;
    --discovery) discovery=$2; shift 2 ;;
    --clock) clock=$2; shift 2 ;;
    --after) after=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "discovery_capture.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
scenario=$top/deploy/scenarios/open-$robots.yaml
[ -f "$scenario" ] || { echo "discovery_capture.sh: no deploy/scenarios/open-$robots.yaml (tools/bench/open_field.py $robots writes it)" >&2; exit 2; }
check_discovery "$discovery"
case $clock in lockstep | realtime) ;; *) echo "discovery_capture.sh: --clock: expected lockstep or realtime, found $clock" >&2; exit 2 ;; esac
command -v tcpdump > /dev/null || { echo "discovery_capture.sh: needs tcpdump" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "discovery_capture.sh: needs root (a network namespace of its own)" >&2; exit 2; }
if [ -z "${ERC_CAPTURE_ISOLATED:-}" ]; then
  export ERC_CAPTURE_ISOLATED=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" --robots "$robots" --discovery "$discovery" \
    --clock "$clock" --after "$after" --window "$window" --domain "$domain" ${sets[@]+"${sets[@]}"}
fi
work_dir 'kill "${launch:-}" 2> /dev/null || true; wait 2> /dev/null || true'
args=(--set time.limit_s=10)
[ "$clock" = realtime ] && args=(--clock realtime --set time.step_s=0.1 --set time.limit_s=10)
"$build/bin/erc-launch" "$scenario" --domain "$domain" --discovery "$discovery" --set run.startup_timeout_s=60 \
  "${args[@]}" ${sets[@]+"${sets[@]}"} --summary "$work/s.json" --quiet > "$work/launch.out" 2>&1 &
launch=$!
sleep "$after"
base=$((7400 + 250 * domain))
# Only the headers are kept (-s 200): the counts need the submessage headers of each datagram.
timeout "$window" tcpdump -i lo -s 200 -w "$work/start.pcap" "udp portrange $base-$((base + 249))" 2> "$work/tcpdump.err" || true
echo "open-$robots, $discovery discovery, $clock: ${window} s captured from ${after} s after the launch"
"$py" "$top/tools/bench/discovery_capture.py" "$work/start.pcap" "$domain"
wait "$launch" || true
launch=""
"$py" - "$work/s.json" << 'PYEOF'
import json, sys
try:
    s = json.load(open(sys.argv[1]))
    print(f"run: {s['outcome']}, {s['steps']} steps, start-up {s['startup_wall_s']:.2f} s")
except (OSError, ValueError, KeyError):
    print("run: no summary")
PYEOF
