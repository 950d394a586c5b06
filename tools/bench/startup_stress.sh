#!/usr/bin/env bash
# Starts a swarm N times in a row and counts the start-ups that fail (a world or agent that
# never hears the others: outcome agent_lost "(start-up)", or no summary at all). Each run is cut
# short after a second of simulated time: only the start matters. Also counts the runs in which
# a process crashed (killed by a signal it did not ask for, or a failed assertion, as Debian's
# Fast DDS keeps its asserts), and the datagrams the kernel dropped because a receiving socket's
# buffer was full (UDP RcvbufErrors of the run's own network namespace). Runs inside a private
# network namespace with only loopback when the machine allows (the drops are counted only then).
# Usage: tools/bench/startup_stress.sh [RUNS=200] [SCENARIO=safe-pentagon] [DOMAIN=150]
#          [--clock realtime|lockstep] [--discovery auto|simple|server|single-server] [--startup-timeout S]
#          [--time-scale X] [--dds-profiles FILE] [--set KEY=VALUE ...]
#        (build first; realtime runs at time scale 4 unless --time-scale says otherwise)
# e.g. tools/bench/startup_stress.sh 20 deploy/scenarios/open-100.yaml --clock lockstep \
#        --discovery server --startup-timeout 60 --set sensing.comm_range_m=3
source "$(dirname "$0")/lib.sh"
all_args=("$@")
positional=() clock=realtime discovery=auto startup_timeout="" time_scale=4 profiles="" sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --clock) clock=$2; shift 2 ;;
    --discovery) discovery=$2; shift 2 ;;
    --startup-timeout) startup_timeout=$2; shift 2 ;;
    --time-scale) time_scale=$2; shift 2 ;;
    --dds-profiles) profiles=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "startup_stress.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) positional+=("$1"); shift ;;
  esac
done
runs=${positional[0]:-200}
scenario=${positional[1]:-$top/deploy/scenarios/safe-pentagon.yaml}
domain=${positional[2]:-150}
case $clock in realtime | lockstep) ;; *) echo "startup_stress.sh: --clock: expected realtime or lockstep, found $clock" >&2; exit 2 ;; esac
check_discovery "$discovery"
[ -f "$scenario" ] || { echo "startup_stress.sh: $scenario: no such scenario" >&2; exit 2; }
[ -z "$profiles" ] || [ -f "$profiles" ] || { echo "startup_stress.sh: --dds-profiles: $profiles: no such file" >&2; exit 2; }
if [ -z "${ERC_ISOLATED:-}" ] && unshare -n true 2> /dev/null; then
  export ERC_ISOLATED=1 ERC_STRESS_OWN_NETNS=1
  exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" ${all_args[@]+"${all_args[@]}"}
fi
work_dir
args=(--set time.limit_s=1 --domain "$domain" --discovery "$discovery")
[ "$clock" = realtime ] && args+=(--clock realtime --time-scale "$time_scale")
[ -n "$startup_timeout" ] && args+=(--set "run.startup_timeout_s=$startup_timeout")
[ -n "$profiles" ] && args+=(--dds-profiles "$profiles")
# The kernel's count of datagrams dropped at a full receive buffer, in this namespace.
rcvbuf_drops() { awk '/^Udp: [0-9]/ { print $6 }' /proc/net/snmp; }
failed=0
crashed=0
dropped_runs=0
: > "$work/times"
for i in $(seq 1 "$runs"); do
  rm -f "$work/summary.json"
  drops_before=$(rcvbuf_drops)
  "$build/bin/erc-launch" "$scenario" "${args[@]}" ${sets[@]+"${sets[@]}"} \
    --summary "$work/summary.json" --quiet > "$work/out" 2>&1 || true
  drops=$(($(rcvbuf_drops) - drops_before))
  verdict=$("$py" - "$work/summary.json" <<'PYEOF'
import json, sys
try:
    s = json.load(open(sys.argv[1]))
except (OSError, ValueError):
    print("fail no summary")
    sys.exit()
bad = s["outcome"] == "agent_lost" and "start-up" in s.get("reason", "")
print("%s %.3f %s" % ("fail" if bad else "ok", s.get("startup_wall_s", 0.0), s.get("reason", "")))
PYEOF
)
  set -- $verdict
  if grep -q "killed by signal\|Assertion\|Aborted" "$work/out"; then
    crashed=$((crashed + 1))
    echo "run $i: a process crashed:"
    grep "killed by signal\|Assertion\|Aborted" "$work/out" | sed 's/^/    /' | head -5
  fi
  [ "$drops" -gt 0 ] && dropped_runs=$((dropped_runs + 1))
  if [ "$1" = fail ]; then
    failed=$((failed + 1))
    echo "run $i: start-up failed: ${verdict#fail }"
    sed 's/^/    /' "$work/out" | tail -20
  else
    echo "$2 $drops" >> "$work/times"
  fi
  printf '\r%d/%d runs, %d failed' "$i" "$runs" "$failed" >&2
done
echo >&2
times=$("$py" - "$work/times" <<'PYEOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1]) if line.strip()]
if not rows:
    print("no start-up succeeded")
    sys.exit()
t = sorted(float(r[0]) for r in rows)
d = sorted(int(r[1]) for r in rows)
print(f"start-up median {statistics.median(t):.3f} s, fastest {t[0]:.3f} s, slowest {t[-1]:.3f} s; "
      f"datagrams dropped at full receive buffers per run: median {statistics.median(d):.0f}, most {d[-1]}")
PYEOF
)
[ -n "${ERC_STRESS_OWN_NETNS:-}" ] || times="$times (drops counted for the whole host: no namespace of its own)"
echo "$runs $clock start-ups of $(basename "$scenario") ($discovery discovery): $failed failed, $crashed with a crashed process, $dropped_runs with dropped datagrams; $times"
[ "$failed" -eq 0 ] && [ "$crashed" -eq 0 ]
