#!/usr/bin/env bash
# Benchmark (not a test): the open-field swarms of deploy/scenarios/open-N.yaml as real processes
# on this host, 1 erc-world + N erc-agent. For each N: lockstep (start-up, from the world's process
# start to every agent's first command; steps per second, times real time, launch to exit) and
# realtime at 10 Hz (outcome, start-up, and the share of peer states each agent had within one
# period, summed over the agents); for both, the CPU the whole swarm used (share of all cores,
# launch to exit), the same while the run goes on after its start-up (the run's first and last
# second left out: what a swarm at work costs, without its discovery) and the memory per agent (PSS,
# median of the agents, sampled while they run).
# Runs inside a private network namespace with only loopback when the machine allows. Each run is
# bounded: lockstep by --steps, realtime by --seconds, and by the scenario's start-up timeout.
# Usage: tools/bench/scale_bench.sh [--counts "10 25 50 100"] [--discovery auto|simple|server|single-server]
#          [--steps 200] [--seconds 20] [--domain 170] [--startup-timeout 60] [--set KEY=VALUE ...]
#          (build first; --set goes to every run, e.g. --set sensing.comm_range_m=3)
source "$(dirname "$0")/lib.sh"
counts="10 25 50 100" discovery=auto steps=200 seconds=20 domain=170 startup=60 sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --counts) counts=$2; shift 2 ;;
    --discovery) discovery=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --startup-timeout) startup=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "scale_bench.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
check_discovery "$discovery"
for n in $counts; do
  [ -f "$top/deploy/scenarios/open-$n.yaml" ] || { echo "scale_bench.sh: no deploy/scenarios/open-$n.yaml (tools/bench/open_field.py $n writes it)" >&2; exit 2; }
done
if [ -z "${ERC_ISOLATED:-}" ] && unshare -n true 2> /dev/null; then
  export ERC_ISOLATED=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" --counts "$counts" --discovery "$discovery" \
    --steps "$steps" --seconds "$seconds" --domain "$domain" --startup-timeout "$startup" ${sets[@]+"${sets[@]}"}
fi
work_dir
cores=$(nproc)

# pss_sampler FILE: every second, the PSS (kB) of each agent of this domain, one line per sample.
pss_sampler() {
  while true; do
    local line=""
    for pid in $(pgrep -f "erc-agent .*--domain $domain( |\$)" || true); do
      local kb
      kb=$(awk '/^Pss:/ {print $2}' "/proc/$pid/smaps_rollup" 2> /dev/null || true)
      [ -n "$kb" ] && line="$line $kb"
    done
    [ -n "$line" ] && echo "$line" >> "$1"
    sleep 1
  done
}

# cpu_sampler FILE: twice a second, the time and the CPU ticks (user + system) the processes of
# this domain (the launcher, the servers, the world, the agents) have used so far.
cpu_sampler() {
  while true; do
    local ticks=0 before
    before=$(date +%s.%N)
    for pid in $(pgrep -f -- "--domain $domain( |\$)" || true); do
      ticks=$((ticks + $(awk '{print $14 + $15}' "/proc/$pid/stat" 2> /dev/null || echo 0)))
    done
    # Reading a hundred processes takes a while on a busy machine: the middle of it.
    echo "$(awk -v a="$before" -v b="$(date +%s.%N)" 'BEGIN {printf "%.3f", (a + b) / 2}') $ticks" >> "$1"
    sleep 0.5
  done
}

# run MODE N: one run; prints "wall_s cpu_s end_time" and leaves summary, PSS and CPU samples in
# $work.
run() {
  local mode=$1 n=$2 args=()
  if [ "$mode" = lockstep ]; then
    args=(--set "time.limit_s=$(awk -v s="$steps" 'BEGIN {print s * 0.05}')")
  else
    args=(--clock realtime --set time.step_s=0.1 --set "time.limit_s=$seconds")
  fi
  rm -f "$work/summary.json" "$work/pss" "$work/cpu"
  pss_sampler "$work/pss" &
  local sampler=$!
  cpu_sampler "$work/cpu" &
  local cpu_sampler_pid=$!
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$work/time" "$build/bin/erc-launch" "$top/deploy/scenarios/open-$n.yaml" \
    --domain "$domain" --discovery "$discovery" --set "run.startup_timeout_s=$startup" "${args[@]}" ${sets[@]+"${sets[@]}"} \
    --summary "$work/summary.json" --quiet > "$work/out-$mode-$n" 2>&1 || true
  end=$(date +%s.%N)
  kill $sampler $cpu_sampler_pid 2> /dev/null || true
  wait $sampler $cpu_sampler_pid 2> /dev/null || true
  echo "$(awk -v a="$end" -v b="$start" 'BEGIN {print a - b}') $(awk 'END {print $1 + $2}' "$work/time") $end"
}

echo "open-field swarms as real processes, $discovery discovery, $cores cores; lockstep $steps steps, realtime 10 Hz for $seconds s${sets[*]+; ${sets[*]}}"
printf '%-6s %-9s %-22s %10s %9s %8s %9s %12s %7s %9s %9s %10s\n' robots mode outcome startup_s steps steps/s x_real launch_exit_s cpu_% run_cpu_% pss_MB on_time_%
for n in $counts; do
  for mode in lockstep realtime; do
    read -r wall cpu end < <(run "$mode" "$n")
    "$py" - "$work/summary.json" "$work/pss" "$n" "$mode" "$wall" "$cpu" "$cores" "$work/out-$mode-$n" "$work/cpu" "$end" "$(getconf CLK_TCK)" << 'PYEOF'
import json, re, statistics, sys
path, pss_path, n, mode, wall, cpu, cores = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], float(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7])
cpu_path, end, tick_hz = sys.argv[9], float(sys.argv[10]), int(sys.argv[11])
# Each realtime agent says at its end how many peer states of the step before it had at each
# new step's odometry: "peer states within one period: X of Y".
on_time = due = 0
for m in re.finditer(r"peer states within one period: (\d+) of (\d+)", open(sys.argv[8], errors="replace").read()):
    on_time, due = on_time + int(m.group(1)), due + int(m.group(2))
delivered = f"{100 * on_time / due:.2f}" if due else "-"
try:
    s = json.load(open(path))
except (OSError, ValueError):
    s = {"outcome": "no summary", "steps": 0, "wall_time_s": 0.0, "startup_wall_s": 0.0, "travel_time_s": 0.0}
samples = []
try:
    for line in open(pss_path):
        values = [int(v) for v in line.split()]
        if len(values) >= n: samples = values  # the last sample with every agent in it
except OSError:
    pass
pss = statistics.median(samples) / 1024 if samples else float("nan")
steps = s.get("steps", 0)
run_s = max(s.get("wall_time_s", 0.0) - s.get("startup_wall_s", 0.0), 1e-9)
outcome = s["outcome"] + (" (start-up)" if s["outcome"] == "agent_lost" and steps == 0 else "")
started = steps > 0
sim_s = steps * 0.05 if mode == "lockstep" else steps * 0.1
# The run after its start-up: it ended about when the launcher did (which then only stops the
# processes), and began its world's run time before that; a second at each end is left out.
used = []
try:
    for line in open(cpu_path):
        t, ticks = line.split()
        used.append((float(t), int(ticks)))
except (OSError, ValueError):
    pass
window = [u for u in used if end - run_s + 1 <= u[0] <= end - 1] if started else []
run_cpu = (f"{100 * (window[-1][1] - window[0][1]) / tick_hz / (window[-1][0] - window[0][0]) / cores:.0f}"
           if len(window) >= 2 and window[-1][0] > window[0][0] else "-")
print(f"{n:<6} {mode:<9} {outcome:<22} {s.get('startup_wall_s', 0.0) if started else float('nan'):>10.2f} {steps:>9} "
      f"{steps / run_s if started else 0:>8.1f} {sim_s / run_s if started else 0:>9.2f} {wall:>12.1f} {100 * cpu / wall / cores:>7.0f} {run_cpu:>9} {pss:>9.1f} {delivered:>10}")
PYEOF
  done
done
