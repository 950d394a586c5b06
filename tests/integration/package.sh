#!/usr/bin/env bash
# The install package: install into a temporary prefix, build the example controller against it
# with find_package(erc), and run a swarm whose every robot is the example agent.
source "$(dirname "$0")/lib.sh"
isolate "$@"
prefix=$WORK/prefix
cmake --install "$ERC_BUILD" --prefix "$prefix" > "$WORK/install.log" || { cat "$WORK/install.log"; fail "install"; }
for f in bin/erc-agent bin/erc-world bin/erc-launch share/erc/dds/erc_profiles.xml \
         share/erc/scenarios/paper-pentagon.yaml lib/cmake/erc/ercConfig.cmake include/erc/idl/erc_msgs.h \
         include/erc/agent/agent_main.h include/erc/common/wire/wire.h include/erc/idl/idl_text.h; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
cmake -S "$ERC_TOP/tests/package/example_controller" -B "$WORK/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; fail "configure"; }
cmake --build "$WORK/example" -j2 > "$WORK/build.log" 2>&1 || { cat "$WORK/build.log"; fail "build"; }
agent=$WORK/example/example-agent
"$agent" --list-controllers > "$WORK/names"
cat "$WORK/names"
[ "$(cat "$WORK/names")" = "$(printf 'erc\napf\niapf\nexternal:example')" ] || fail "--list-controllers"
# The example's own key: checked by the program that runs the controller, before anything starts
# (the installed launcher keeps it as given and asks the agent program), and recorded.
set +e
"$prefix/bin/erc-launch" "$ERC_TOP/tests/package/open-field.yaml" --agent-bin "$agent" --domain "$ERC_DOMAIN" \
  --set controller.example_gain=-1 > "$WORK/bad-gain" 2>&1; rc=$?
set -e
cat "$WORK/bad-gain"
[ $rc -eq 2 ] || fail "a bad controller.example_gain: exit code $rc, expected 2"
grep -qF -- "--set controller.example_gain=-1: controller.example_gain: expected a number in [0, 10], found -1" "$WORK/bad-gain" ||
  fail "a bad controller.example_gain is not reported with its key and bounds"
"$agent" "$ERC_TOP/tests/package/open-field.yaml" --check --set controller.lambda=8 > "$WORK/other-key" &&
  fail "--check took a key of another controller"
grep -qF "controller.lambda: expected one of name, v_ref_mps, u_ref, example_gain, found lambda" "$WORK/other-key" ||
  fail "--check: $(cat "$WORK/other-key")"
# The installed launcher starts the installed world; every robot is the example agent.
set +e
"$prefix/bin/erc-launch" "$ERC_TOP/tests/package/open-field.yaml" --agent-bin "$agent" --domain "$ERC_DOMAIN" \
  --summary "$WORK/summary.json" --record "$WORK/run" --quiet > "$WORK/out" 2>&1; rc=$?
set -e
cat "$WORK/out"
[ $rc -eq 0 ] || fail "exit code $rc, expected 0"
[ "$(json "$WORK/summary.json" outcome)" = success ] || fail "outcome"
grep -q "^  example_gain: 1.0$" "$WORK/run/scenario.yaml" || fail "the recorded scenario lacks controller.example_gain"
# The example's own code drove the robots: it decides mode "none", which ERC never does.
"$PY" - "$WORK/run/steps.csv" <<'PYEOF' || fail "the example controller did not decide every step"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))[5:]  # after the start rows
modes = {r["mode"] for r in rows}
print("modes decided after the start:", modes, "in", len(rows), "rows")
sys.exit(0 if rows and modes == {"none"} else 1)
PYEOF
assert_no_leftovers
echo PASS
