#!/usr/bin/env bash
# Every scenario the project ships runs with `erc-launch FILE` and nothing else a user would have
# to know: lockstep, as the files say, with only a time limit of 1 s (and this test's own domain).
# Each must start and run its 20 steps to the time limit; the launcher says which discovery it
# chose, simple up to 35 robots and one server beyond.
source "$(dirname "$0")/lib.sh"
isolate "$@"
for file in "$SCEN"/*.yaml; do
  name=$(basename "$file" .yaml)
  start=$(date +%s.%N)
  rc=$(status_of "$WORK/$name.out" "$LAUNCH" "$file" --set time.limit_s=1 --domain "$ERC_DOMAIN" \
    --summary "$WORK/$name.json" --quiet 2> /dev/null)
  took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
  [ -f "$WORK/$name.json" ] || { cat "$WORK/$name.out"; fail "$name: no summary (exit $rc)"; }
  outcome=$(json "$WORK/$name.json" outcome) steps=$(json "$WORK/$name.json" steps)
  robots=$("$PY" -c 'import sys, yaml; s = yaml.safe_load(open(sys.argv[1])); r = s["robots"]; print(r.get("count") or len(r["starts"]))' "$file")
  expected=simple
  [ "$robots" -gt 35 ] && expected=single-server
  grep -q "discovery: $expected ($robots robots" "$WORK/$name.out" || { cat "$WORK/$name.out"; fail "$name: the launcher did not say it chose $expected discovery"; }
  echo "$name: $robots robots, $expected discovery, $outcome after $steps steps, exit $rc, $took s launch to exit"
  [ "$outcome" = timeout ] && [ "$steps" = 20 ] && [ "$rc" = 1 ] || { cat "$WORK/$name.out"; fail "$name: expected the time limit after 20 steps (exit 1)"; }
done
assert_no_leftovers
echo PASS
