#!/usr/bin/env bash
# One agent that joins seconds after the others (as the last of a hundred may): in lockstep the
# world waits for every robot's first command as long as the start-up timeout allows, and so must
# the robots that commanded already, for step 1. Robot 4 starts 4 s late here, twice the time a
# robot waits for its sensors once the run is under way (twice the agent timeout of 1 s). With a
# communication range nobody is within, no robot waits for robot 4's state before its own first
# command (with one, they would wait for it at step 0 and never see the problem). The run must
# start with all five and go on to its time limit (5 s simulated: a timeout, a result, exit 1),
# none of them lost.
source "$(dirname "$0")/lib.sh"
isolate "$@"
mkdir -p "$WORK/bin"
ln -s "$ERC_BUILD/bin/erc-world" "$WORK/bin/erc-world"
cat > "$WORK/bin/erc-agent" <<SH
#!/usr/bin/env bash
case " \$* " in *" --id 4 "*) sleep 4 ;; esac
exec "$ERC_BUILD/bin/erc-agent" "\$@"
SH
chmod +x "$WORK/bin/erc-agent"
start=$(date +%s.%N)
rc=$(status_of "$WORK/out" env ERC_BIN_DIR="$WORK/bin" "$LAUNCH" "$SCEN/safe-pentagon.yaml" \
  --set run.agent_timeout_s=1 --set run.startup_timeout_s=20 --set sensing.comm_range_m=0.1 \
  --set time.limit_s=5 --domain "$ERC_DOMAIN" --summary "$WORK/s.json" --quiet)
[ "$rc" -eq 1 ] || fail "erc-launch exited $rc, expected 1 (a result: the time limit)"
[ "$(json "$WORK/s.json" outcome)" = timeout ] || fail "outcome $(json "$WORK/s.json" outcome), expected timeout"
[ "$(json "$WORK/s.json" lost_robots)" = "[]" ] || fail "lost robots $(json "$WORK/s.json" lost_robots)"
waited=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN { print a - b }')
awk -v w="$waited" 'BEGIN { exit !(w >= 4) }' || fail "the run took $waited s: robot 4 was not late"
assert_no_leftovers
echo "PASS (launch to exit $waited s)"
