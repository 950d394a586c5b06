#!/usr/bin/env bash
# Benchmark (not a test): what --record costs a run (the CSV files, summary.json and run.mcap),
# launch to exit, in interleaved pairs (a run without, a run with, REPEATS times), for the
# distributed lockstep run and the in-process runner; and run.mcap's size per robot and simulated
# second. With BASE_BUILD, the build of another revision (e.g. one before run.mcap), also pairs
# of recorded runs of that build and this one: what this build's recording adds. Usage:
#   tools/bench/record_cost.sh [SCENARIO] [REPEATS] [BASE_BUILD]     (build first: deploy/build.sh)
source "$(dirname "$0")/lib.sh"
scenario=${1:-$top/deploy/scenarios/safe-pentagon.yaml}
repeats=${2:-10}
base=${3:-}
domain=${ERC_DOMAIN:-91}
[ -z "$base" ] || [ -x "$base/bin/erc-launch" ] || { echo "record_cost.sh: $base/bin/erc-launch is missing" >&2; exit 2; }
work_dir

run() {  # mode recorded index [BUILD]: the launch-to-exit microseconds, the summary, the recording
  local mode=$1 rec=$2 i=$3 bin=${4:-$build}/bin start end args=()
  [ "$rec" != no ] && args=(--record "$work/rec-$mode-$i")
  start=$(date +%s%N)
  if [ "$mode" = inprocess ]; then
    "$bin/erc-sim" "$scenario" --summary "$work/$mode-$rec-$i.json" --quiet "${args[@]}" > /dev/null || [ $? -eq 1 ]
  else
    "$bin/erc-launch" "$scenario" --domain "$domain" --summary "$work/$mode-$rec-$i.json" --quiet "${args[@]}" > /dev/null 2>&1 || [ $? -eq 1 ]
  fi
  end=$(date +%s%N)
  echo $(((end - start) / 1000)) > "$work/$mode-$rec-$i.us"
}
for i in $(seq "$repeats"); do
  for mode in lockstep inprocess; do
    run $mode no "$i"
    run $mode yes "$i"
    if [ -n "$base" ]; then
      [ "$i" -gt 1 ] && rm -rf "$work/rec-$mode-$i"
      run $mode base "$i" "$base"
    fi
  done
  [ "$i" -gt 1 ] && rm -rf "$work/rec-lockstep-$i" "$work/rec-inprocess-$i"
done

"$py" - "$work" "$repeats" "$(basename "$scenario")" "$(nproc)" "$base" <<'PYEOF'
import json, os, statistics, sys
work, repeats, name, cores, base = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
us = lambda m, r, i: int(open(f"{work}/{m}-{r}-{i}.us").read()) / 1e6
print(f"scenario {name}, {repeats} interleaved pairs, {cores} cores; launch to exit, medians")
def rows(reference):  # each runner: the medians of `reference` and of the recorded runs, and of their ratios
    for mode in ("lockstep", "inprocess"):
        ref = [us(mode, reference, i) for i in range(1, repeats + 1)]
        with_ = [us(mode, "yes", i) for i in range(1, repeats + 1)]
        ratio = statistics.median(w / r for w, r in zip(with_, ref))
        label = "distributed lockstep" if mode == "lockstep" else "in-process runner"
        print(f"{label:<22}{statistics.median(ref):>8.3f} s{statistics.median(with_):>8.3f} s{ratio:>24.3f}x")
print(f"{'runner':<22}{'without':>10}{'with':>10}{'ratio (median of pairs)':>26}")
rows("no")
if base:
    print(f"recorded runs, {base} against this build:")
    rows("base")
s = json.load(open(f"{work}/lockstep-yes-1.json"))
robots = len([l for l in open(f"{work}/rec-lockstep-1/steps.csv")][1:]) // (s["steps"] + 1)
size = os.path.getsize(f"{work}/rec-lockstep-1/run.mcap")
sim_s = s["steps"] * (s["travel_time_s"] / s["steps"] if s["steps"] else 0)
print(f"run.mcap: {size / 1e6:.2f} MB for {robots} robots and {sim_s:.1f} s simulated: "
      f"{size / robots / sim_s / 1e3:.1f} kB per robot and second (steps.csv: "
      f"{os.path.getsize(f'{work}/rec-lockstep-1/steps.csv') / robots / sim_s / 1e3:.1f} kB)")
PYEOF
