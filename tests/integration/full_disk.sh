#!/usr/bin/env bash
# A disk that fills up while a run records: the world says which file could not be written and
# why in one line, ends the run for every agent, and the launcher exits 2 with nothing left
# running and no temporary file left behind. The disk is a 48 KB tmpfs in a mount namespace of
# the test's own (needs root; skipped otherwise).
source "$(dirname "$0")/lib.sh"
if [ -z "${ERC_MOUNT_NS:-}" ]; then
  if [ "$(id -u)" -ne 0 ] || ! unshare -m true 2> /dev/null; then
    echo "SKIP: needs root for a mount namespace"
    exit 77
  fi
  export ERC_MOUNT_NS=1
  rm -rf "$WORK"
  exec unshare -m bash "$0" "$@"
fi
isolate "$@"
mkdir -p "$WORK/disk"
mount -t tmpfs -o size=48k tmpfs "$WORK/disk"
trap 'umount "$WORK/disk" 2> /dev/null; rm -rf "$WORK"' EXIT
rc=0
"$LAUNCH" "$SCEN/safe-pentagon.yaml" --domain "$ERC_DOMAIN" --record "$WORK/disk/run" --quiet > "$WORK/out" 2>&1 || rc=$?
cat "$WORK/out" >&2
[ $rc -eq 2 ] || fail "exit code $rc, expected 2"
grep -qx "erc-world: error: $WORK/disk/run/steps.csv: cannot write: No space left on device" "$WORK/out" ||
  fail "no line naming the file and the reason"
[ "$(grep -c "error" "$WORK/out")" -le 2 ] || fail "more than the world's line and the launcher's"
ls "$WORK/disk/run" > "$WORK/files"
grep -q "\.tmp$" "$WORK/files" && fail "a temporary file was left: $(cat "$WORK/files")"
grep -q "summary.json" "$WORK/files" && fail "a summary of an unfinished recording"
# The in-process runner on the emptied disk: the same line, exit 2.
rm -rf "$WORK/disk/run"
rc=0
"$SIM" "$SCEN/safe-pentagon.yaml" --record "$WORK/disk/sim" --quiet > "$WORK/sim.out" 2>&1 || rc=$?
cat "$WORK/sim.out" >&2
[ $rc -eq 2 ] || fail "erc-sim: exit code $rc, expected 2"
grep -qx "erc-sim: error: $WORK/disk/sim/steps.csv: cannot write: No space left on device" "$WORK/sim.out" || fail "erc-sim: message"
assert_no_leftovers
echo PASS
