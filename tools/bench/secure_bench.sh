#!/usr/bin/env bash
# Benchmark (not a test): what security costs a distributed lockstep run. Runs SCENARIO as a
# plain swarm and as a secure one (deploy/security/make-certs.sh, erc-launch --secure) in turns,
# REPEATS times each, and prints the medians of launch to exit, the start-up (discovery and, when
# secure, authentication) and the run after it, and steps per second. Usage:
#   tools/bench/secure_bench.sh [SCENARIO] [REPEATS]     (build first: deploy/build.sh)
source "$(dirname "$0")/lib.sh"
scenario=${1:-$top/deploy/scenarios/published-pentagon.yaml}
repeats=${2:-5}
domain=${ERC_DOMAIN:-91}
work_dir
ERC_SIM=$build/bin/erc-sim "$top/deploy/security/make-certs.sh" "$scenario" "$work/certs" > /dev/null

run() {  # mode index
  local extra=()
  [ "$1" = secure ] && extra=(--secure "$work/certs")
  local start end
  start=$(date +%s.%N)
  "$build/bin/erc-launch" "$scenario" --domain "$domain" --summary "$work/$1-$2.json" --record "$work/$1-$2" \
    --quiet "${extra[@]}" > /dev/null || [ $? -eq 1 ]
  end=$(date +%s.%N)
  echo "$start $end" > "$work/$1-$2.time"
}
# The CPU time the hypervisor took from this machine meanwhile (steal): a share above a few
# per cent slows every run.
read -r _ u n sy id io irq sirq st _ < /proc/stat
before="$((u + n + sy + id + io + irq + sirq + st)) $st"
for i in $(seq "$repeats"); do
  run plain "$i"
  run secure "$i"
  echo "run $i of $repeats done" >&2
done
read -r _ u n sy id io irq sirq st _ < /proc/stat
after="$((u + n + sy + id + io + irq + sirq + st)) $st"
steal=$(echo "$before $after" | awk '{ printf "%.0f", 100 * ($4 - $2) / ($3 - $1) }')
cmp -s "$work/plain-1/steps.csv" "$work/secure-1/steps.csv" && same=yes || same=no

"$py" - "$work" "$repeats" "$(basename "$scenario")" "$(nproc)" "$same" "$steal" <<'PYEOF'
import json, statistics, sys
work, repeats, name, cores, same, steal = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6]
print(f"scenario {name}, {repeats} runs each, {cores} cores, CPU steal {steal} %; "
      f"secure recording identical to the plain one: {same}")
print(f"{'mode':<8}{'steps':>7}{'launch to exit s':>18}{'start-up s':>12}{'run s':>8}{'steps/s':>10}{'x real time':>13}")
med = {}
for mode in ("plain", "secure"):
    runs = [json.load(open(f"{work}/{mode}-{i}.json")) for i in range(1, repeats + 1)]
    waits = []
    for i in range(1, repeats + 1):
        a, b = map(float, open(f"{work}/{mode}-{i}.time").read().split())
        waits.append(b - a)
    steps, sim = runs[0]["steps"], runs[0]["travel_time_s"]
    startup = statistics.median(r["startup_wall_s"] for r in runs)
    after = statistics.median(r["wall_time_s"] - r["startup_wall_s"] for r in runs)
    med[mode] = (statistics.median(waits), startup, after)
    print(f"{mode:<8}{steps:>7}{med[mode][0]:>18.2f}{startup:>12.2f}{after:>8.2f}{steps / after:>10.0f}{sim / after:>13.1f}")
p, s = med["plain"], med["secure"]
print(f"secure / plain: launch to exit {s[0] / p[0]:.1f}x, start-up {s[1] / p[1]:.1f}x, run {s[2] / p[2]:.2f}x")
PYEOF
