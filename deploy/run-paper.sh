#!/usr/bin/env bash
# The main job: builds, then runs the paper's pentagon scenario as one erc-world and five
# erc-agent processes over DDS (loopback only), with the live monitor when on a terminal, and
# prints the result summary.
# Extra arguments go to erc-launch, e.g. --clock realtime --time-scale 2, or another scenario
# with --scenario FILE.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
bash "$top/deploy/build.sh"
scenario=$top/deploy/scenarios/paper-pentagon.yaml
if [ "${1:-}" = "--scenario" ]; then scenario=$2; shift 2; fi
out=${ERC_RUN_DIR:-$top/runs/$(basename "$scenario" .yaml)}
monitor=()
# On a terminal the live dashboard shows the run (q closes it; the run goes on), paced at 3x real
# time so that there is something to watch; the trajectory is the same as unpaced.
if [ -t 0 ] && [ -t 1 ]; then monitor=(--monitor --pace 3); fi
echo "Running $(basename "$scenario") as 1 world + 1 agent process per robot; recording to $out"
exec "$build/tools/erc-launch" "$scenario" --record "$out" "${monitor[@]}" "$@"
