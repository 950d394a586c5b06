#!/usr/bin/env bash
# Process faults on real processes: 10 realtime runs (time scale 1) of each paper shape with the
# safe preset, where robot 2's agent is killed (SIGKILL) at t = 12 s and a new agent process for
# it starts 3 s later; then 10 per shape where it is stopped (SIGSTOP) at t = 12 s for 2 s. One
# run at a time. Checks that no swarm process and no new /dev/shm file is left, and counts the
# runs whose world saw robot 2 come back as a new incarnation
# (pause: the run is judged the same way). Writes docs/results/process-realtime.md. About 30 minutes.
# Usage: tools/research/results/process_realtime.sh [RUNS_DIR]   (build first; with ERC_BIN_DIR set, the
# programs are taken from there, e.g. a copy that a rebuild meanwhile does not change)
source "$(dirname "$0")/lib.sh"
experiment=$bin/erc-experiment
out=${1:-$top/runs/results}
md=$res/process-realtime.md
shm_before=$(ls /dev/shm | sort)
: > "$md"
for action in restart pause; do
  for_s=3
  [ $action = pause ] && for_s=2
  echo "### $action of robot 2's agent at t = 12 s for $for_s s, realtime, time scale 1" >> "$md"
  echo >> "$md"
  "$experiment" --scenario "$top/deploy/scenarios/paper-pentagon.yaml" "$top/deploy/scenarios/paper-vshape.yaml" \
    --controller erc --preset safe --trials 10 --jitter 0.3 --jobs 1 --set run.clock=realtime \
    --set 'faults.processes[0].robot=2' --set "faults.processes[0].action=$action" \
    --set 'faults.processes[0].at_s=12' --set "faults.processes[0].for_s=$for_s" \
    --domain-base 92 --out "$out/process-realtime-$action" --quiet >> "$md"
  "$py" - "$out/process-realtime-$action/trials" "$action" >> "$md" <<'PY'
import glob, json, os, sys
runs = sorted(glob.glob(os.path.join(sys.argv[1], "*", "summary.json")))
rejoined = sum(any("robot 2 has a new agent" in e["what"] for e in json.load(open(p)).get("faults", [])) for p in runs)
if sys.argv[2] == "restart":
    print(f"\nruns whose world saw robot 2's new incarnation: {rejoined} of {len(runs)}")
PY
  echo >> "$md"
done
left=$(pgrep -af "erc-(world|agent) " || true)
shm_after=$(ls /dev/shm | sort)
new_shm=$(comm -13 <(echo "$shm_before") <(echo "$shm_after") || true)
{
  echo "processes left: ${left:-none}"
  echo "new /dev/shm files: ${new_shm:-none}"
} >> "$md"
cat "$md"
