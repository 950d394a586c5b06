#!/usr/bin/env bash
# Bad input: one clear line, exit code 2, and no process started.
source "$(dirname "$0")/lib.sh"
isolate "$@"
printf 'robots:\n  count: 2\ncontroller:\n  lamda: 8\n' > "$WORK/bad.yaml"
set +e
"$LAUNCH" "$WORK/bad.yaml" --domain "$ERC_DOMAIN" > "$WORK/out" 2>&1; rc=$?
set -e
cat "$WORK/out"
[ $rc -eq 2 ] || fail "exit code $rc, expected 2"
grep -q "bad.yaml:4: controller.lamda: expected one of" "$WORK/out" || fail "message"
set +e
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --set controller.lambda=1 --domain "$ERC_DOMAIN" > "$WORK/out2" 2>&1; rc=$?
"$LAUNCH" "$WORK/missing.yaml" --domain "$ERC_DOMAIN" > "$WORK/out3" 2>&1; rc3=$?
set -e
cat "$WORK/out2" "$WORK/out3"
[ $rc -eq 2 ] && [ $rc3 -eq 2 ] || fail "exit codes $rc $rc3"
grep -q "controller.lambda: expected a number > 2, found 1" "$WORK/out2" || fail "override message"
grep -q "missing.yaml: cannot read" "$WORK/out3" || fail "missing file message"
assert_no_leftovers
echo PASS
