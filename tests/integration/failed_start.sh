#!/usr/bin/env bash
# Agents that never join are a failed start, exit code 2 (not a result, exit 1): erc-world
# alone, in both clocks, and erc-launch with stand-in agents that never speak DDS; nothing is
# left running.
source "$(dirname "$0")/lib.sh"
isolate "$@"
WORLD=$ERC_BUILD/bin/erc-world
for clock in lockstep realtime; do
  rc=$(status_of "$WORK/out" "$WORLD" "$SCEN/paper-pentagon.yaml" --set run.startup_timeout_s=1 \
    --set run.clock=$clock --domain "$ERC_DOMAIN" --summary "$WORK/s.json" --quiet)
  [ "$rc" -eq 2 ] || fail "$clock: erc-world exited $rc, expected 2"
  [ "$(json "$WORK/s.json" outcome)" = agent_lost ] || fail "$clock: outcome $(json "$WORK/s.json" outcome)"
  [ "$(json "$WORK/s.json" lost_robots)" = "[0, 1, 2, 3, 4]" ] || fail "$clock: lost robots"
  grep -q "erc-world: error: start-up failed" "$WORK/out" || fail "$clock: no start-up message"
done
mkdir -p "$WORK/bin"
ln -s "$WORLD" "$WORK/bin/erc-world"
printf '#!/usr/bin/env bash\n[ "$1" = --list-controllers ] && { echo erc; exit 0; }\nwhile true; do sleep 0.2; done\n' > "$WORK/bin/erc-agent"
chmod +x "$WORK/bin/erc-agent"
rc=$(status_of "$WORK/out" env ERC_BIN_DIR="$WORK/bin" "$LAUNCH" "$SCEN/paper-pentagon.yaml" \
  --set run.startup_timeout_s=1 --domain "$ERC_DOMAIN" --quiet)
[ "$rc" -eq 2 ] || fail "erc-launch exited $rc, expected 2"
grep -q "(start-up)" "$WORK/out" || fail "the result does not say start-up"
assert_no_leftovers
echo PASS
