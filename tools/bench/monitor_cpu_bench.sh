#!/usr/bin/env bash
# Benchmark (not a test): erc-monitor's CPU while N simulated robots publish at R Hz, for the
# dashboard (in a tmux terminal of 120x40) and for --json. Usage:
#   tools/bench/monitor_cpu_bench.sh [ROBOTS] [RATE_HZ] [SECONDS]      (build first)
source "$(dirname "$0")/lib.sh"
robots=${1:-20} rate=${2:-20} secs=${3:-20}
domain=${ERC_DOMAIN:-91}
work_dir 'tmux kill-server 2> /dev/null || true'
export TMUX_TMPDIR=$work
ticks=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

measure() {  # label pid
  sleep 3  # discovery and warm-up
  local a b
  a=$(cpu_ticks "$2")
  sleep "$secs"
  b=$(cpu_ticks "$2")
  "$py" -c "import sys; print('%-22s %6.2f %% of one core over %s s' % (sys.argv[1], 100.0 * (int(sys.argv[3]) - int(sys.argv[2])) / int(sys.argv[4]) / float(sys.argv[5]), sys.argv[5]))" \
    "$1" "$a" "$b" "$ticks" "$secs"
}

echo "$robots robots publishing at $rate Hz ($((robots * rate)) states/s), $(nproc) cores"
"$build/bin/erc-fake-swarm" --domain "$domain" --robots "$robots" --rate "$rate" --duration $((2 * secs + 10)) &
swarm=$!
tmux new-session -d -s bench -x 120 -y 40 "$build/bin/erc-monitor --domain $domain --accept-any-sender"
sleep 0.5
mon=$(pgrep -x erc-monitor | head -1)
measure "dashboard (tmux)" "$mon"
tmux capture-pane -p -t bench | head -3
tmux kill-session -t bench
"$build/bin/erc-monitor" --domain "$domain" --accept-any-sender --json --interval 0.2 > /dev/null &
mon=$!
measure "--json every 0.2 s" "$mon"
kill $mon $swarm 2> /dev/null || true
wait 2> /dev/null || true
