#!/usr/bin/env bash
# The main job: builds, then runs the project's default ERC (the `safe` preset) on the paper's
# pentagon scenario as one erc-world and five erc-agent processes over DDS (loopback only),
# with the live monitor when on a terminal, and prints the result summary followed by one line
# comparing it with the other variant on the same map and starts, computed right then with the
# in-process runner (erc-sim).
#   --paper          run the paper's algorithm as stated instead (paper-pentagon.yaml)
#   --scenario FILE  run another scenario (compared when it is a paper-X / safe-X pair)
# Every other argument goes to erc-launch, e.g. --clock realtime --time-scale 2; --set and
# --update also apply to the comparison.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
scenarios=$top/deploy/scenarios
scenario=$scenarios/safe-pentagon.yaml
launch_args=()
sim_args=()  # the overrides that change the run, for the comparison too
while [ $# -gt 0 ]; do
  case $1 in
    --paper) scenario=$scenarios/paper-pentagon.yaml; shift ;;
    --scenario) scenario=${2:?--scenario needs a file}; shift 2 ;;
    --scenario=*) scenario=${1#--scenario=}; shift ;;
    --set | --update) sim_args+=("$1" "${2:?$1 needs a value}"); launch_args+=("$1" "$2"); shift 2 ;;
    --set=* | --update=*) sim_args+=("$1"); launch_args+=("$1"); shift ;;
    *) launch_args+=("$1"); shift ;;
  esac
done
bash "$top/deploy/build.sh" run
name=$(basename "$scenario" .yaml)
out=${ERC_RUN_DIR:-$top/runs/$name}

# The counterpart on the same map and starts: paper-X <-> safe-X.
other=""
case $name in
  paper-*) other=$(dirname "$scenario")/safe-${name#paper-}.yaml ;;
  safe-*) other=$(dirname "$scenario")/paper-${name#safe-}.yaml ;;
esac
[ -n "$other" ] && [ -f "$other" ] || other=""

monitor=()
# On a terminal the live dashboard shows the run (q closes it; the run goes on), paced at 3x real
# time so that there is something to watch; the trajectory is the same as unpaced.
if [ -t 0 ] && [ -t 1 ]; then monitor=(--monitor --pace 3); fi
echo "Running $name as 1 world + 1 agent process per robot; recording to $out"
set +e
"$build/bin/erc-launch" "$scenario" --record "$out" "${monitor[@]}" "${launch_args[@]}"
rc=$?
set -e
# Only after a run that produced a result (not a bad input, failed start or Ctrl-C).
if [ -n "$other" ] && { [ $rc -eq 0 ] || [ $rc -eq 1 ]; } && [ -f "$out/summary.json" ]; then
  cmp_json=$(mktemp)
  trap 'rm -f "$cmp_json"' EXIT
  set +e
  "$build/bin/erc-sim" "$other" --quiet --summary "$cmp_json" "${sim_args[@]}"
  sim_rc=$?
  set -e
  if [ $sim_rc -le 1 ] && [ -s "$cmp_json" ]; then
    python3 - "$out/summary.json" "$cmp_json" "$name" "$(basename "$other" .yaml)" <<'PYEOF'
import json, sys

def label(scenario):
    return "the paper's algorithm" if scenario.startswith("paper-") else "safe ERC"

def result(s):
    o = s["outcome"]
    if o == "success":
        return "success in %.2f s" % s["travel_time_s"]
    if o == "collision" and s["collisions"]:
        c = s["collisions"][0]
        who = ("robots %d, %d" % tuple(c["robots"]) if c["kind"] == "robot_robot"
               else "robot %d, obstacle %s" % (c["robots"][0], c.get("obstacle_name") or c["obstacle"]))
        return "collision at %.2f s (%s)" % (c["t_s"], who)
    return "%s at %.2f s" % (o, s["travel_time_s"])

run, other = (json.load(open(p)) for p in sys.argv[1:3])
parts = [(label(sys.argv[3]) + " (this run)", result(run)), (label(sys.argv[4]) + " (erc-sim)", result(other))]
parts.sort(key=lambda p: not p[0].startswith("the paper"))  # the paper's first
print("; ".join("%s: %s" % p for p in parts))
PYEOF
  fi
fi
exit $rc
