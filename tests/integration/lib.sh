# Shared by the integration tests. Each test runs in a network namespace of its own with only
# the loopback interface (when it can make one), so nothing it starts can reach another host
# whatever a DDS profile says; its DDS domain id is its own, so tests run in parallel.
set -euo pipefail

: "${ERC_BUILD:?set by ctest}" "${ERC_TOP:?set by ctest}" "${ERC_DOMAIN:?set by ctest}"
LAUNCH=$ERC_BUILD/bin/erc-launch
SIM=$ERC_BUILD/bin/erc-sim
PY=/usr/bin/python3
SCEN=$ERC_TOP/deploy/scenarios
WORK=$(mktemp -d /tmp/erc-test-XXXXXX)
trap 'rm -rf "$WORK"' EXIT

# Re-runs the calling script inside `unshare -n` with lo up, once.
isolate() {
  if [ -z "${ERC_ISOLATED:-}" ] && command -v unshare > /dev/null && unshare -n true 2> /dev/null; then
    export ERC_ISOLATED=1
    rm -rf "$WORK"  # the run inside makes its own; exec skips this one's trap
    exec unshare -n bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
  fi
}

fail() { echo "FAIL: $*" >&2; exit 1; }

# The CPU time the hypervisor took from this machine (steal) between two readings of
# cpu_ticks, in per cent: a realtime run misses deadlines when it is high, so the timing tests
# print it beside their result, to tell a slow machine from a slow program.
cpu_ticks() { awk '/^cpu /{ t = 0; for (i = 2; i <= 9; i++) t += $i; print t, $9 }' /proc/stat; }
steal_percent() { echo "$1 $2" | awk '{ d = $3 - $1; printf "%.0f", (d > 0 ? 100 * ($4 - $2) / d : 0) }'; }

# json FILE KEY: a top-level value of a summary.
json() { "$PY" -c 'import json,sys; v=json.load(open(sys.argv[1]))[sys.argv[2]]; print(v if not isinstance(v,(list,dict)) else json.dumps(v))' "$1" "$2"; }

# No project process of this test's domain may be left running.
assert_no_leftovers() {
  sleep 0.3
  local left
  left=$(pgrep -af "erc-(world|agent).*--domain $ERC_DOMAIN( |\$)" || true)
  [ -z "$left" ] || fail "processes left behind: $left"
}

# status_of OUTFILE COMMAND...: runs COMMAND with its stdout and stderr in OUTFILE, shows them
# on stderr and prints its exit code: rc=$(status_of "$WORK/out" cmd args).
status_of() {
  local out=$1 rc=0
  shift
  "$@" > "$out" 2>&1 || rc=$?
  cat "$out" >&2
  echo $rc
}

# Waits until the world of the launcher writing $WORK/out has begun its run (its first progress
# line, so not with --quiet): a process killed or stopped before the world matched it makes a
# failed start, not a fault of the run.
wait_for_run_start() {
  for _ in $(seq 300); do grep -q "erc-world: step 1/" "$WORK/out" && return 0; sleep 0.05; done
  cat "$WORK/out"
  fail "the run did not start"
}

# kill_agent_mid_run ID: kill -9 of robot ID's agent once the run is under way (the world's first
# progress line; a kill before the agent is matched is a start-up failure instead) and a second
# more.
kill_agent_mid_run() {
  wait_for_run_start
  sleep 1
  local victim
  victim=$(pgrep -f "erc-agent .* --id $1 --domain $ERC_DOMAIN( |\$)") || fail "agent $1 not running"
  kill -9 "$victim"
}

# finish_run LAUNCHER_PID CPU_TICKS_BEFORE: waits for the launcher, shows its output and the CPU
# steal meanwhile, and fails unless it exited 0.
finish_run() {
  local rc=0
  wait "$1" || rc=$?
  cat "$WORK/out"
  echo "CPU steal during the run $(steal_percent "$2" "$(cpu_ticks)") %"
  [ $rc -eq 0 ] || fail "exit code $rc, expected 0"
}
