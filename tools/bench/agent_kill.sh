#!/usr/bin/env bash
# kill -9 of one agent mid-run, RUNS times: run i kills robot i mod 5 at 1.5 + 1.1 (i mod 6) wall
# seconds after its agent started, in a realtime run of the 5-robot swarm, and prints each run's
# outcome, the loss and the first collision, then how many runs ended in contact. Extra
# arguments go to erc-launch, e.g. --set run.command_timeout_s=1000 to hold the last command
# until the robot is lost (the world before its watchdog). Runs inside a private network
# namespace with only loopback when the machine allows.
# Usage: tools/bench/agent_kill.sh [RUNS=6] [TIME_SCALE=2] [DOMAIN=156] [erc-launch options...]
source "$(dirname "$0")/lib.sh"
runs=${1:-6}
scale=${2:-2}
domain=${3:-156}
shift $(( $# < 3 ? $# : 3 ))
if [ -z "${ERC_ISOLATED:-}" ] && unshare -n true 2> /dev/null; then
  export ERC_ISOLATED=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$runs" "$scale" "$domain" "$@"
fi
work_dir
contact=0
for i in $(seq 0 $((runs - 1))); do
  robot=$((i % 5))
  at=$("$py" -c "print(1.5 + 1.1 * ($i % 6))")
  rm -f "$work/summary.json"
  "$build/bin/erc-launch" "$top/deploy/scenarios/safe-pentagon.yaml" --clock realtime --time-scale "$scale" \
    --domain "$domain" --summary "$work/summary.json" --quiet "$@" > "$work/out" 2>&1 &
  launcher=$!
  pattern="erc-agent .* --id $robot --domain $domain( |\$)"
  for _ in $(seq 100); do pgrep -f "$pattern" > /dev/null && break; sleep 0.1; done
  sleep "$at"
  victim=$(pgrep -f "$pattern") && kill -9 "$victim"
  wait $launcher || true
  line=$("$py" - "$work/summary.json" "$i" "$robot" "$at" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
loss = s["losses"][0]["t_s"] if s["losses"] else None
c = s["collisions"][0] if s["collisions"] else None
print("run %s: robot %s killed %.1f s after its start (start-up %.2f s): %s at %.2f s; lost at %s; %s" % (
    sys.argv[2], sys.argv[3], float(sys.argv[4]), s["startup_wall_s"], s["outcome"], s["travel_time_s"],
    "-" if loss is None else "%.2f s" % loss,
    "no contact" if c is None else "contact at %.2f s, robots %s" % (c["t_s"], c["robots"])))
PYEOF
)
  echo "$line"
  case "$line" in *"contact at"*) contact=$((contact + 1)) ;; esac
done
echo "$runs kills at time scale $scale: $contact ended in contact"
