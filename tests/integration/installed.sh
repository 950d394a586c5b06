#!/usr/bin/env bash
# An installed package stands alone: install into a temporary prefix, hide the source and build
# trees (a mount namespace with an empty file system over each), and run the installed programs
# on the installed data: an in-process experiment with the safe preset, and a whole swarm
# launched from an installed scenario. Also: the programs configure without GoogleTest (the
# tests are then left out), so that building needs only the build packages. Needs root (mounts).
source "$(dirname "$0")/lib.sh"
isolate "$@"
[ "$(id -u)" -eq 0 ] && unshare -m true 2> /dev/null || { echo "SKIP: needs root for a mount namespace"; exit 77; }

# Without GoogleTest the project still configures, and says the tests are left out.
cmake -S "$ERC_TOP" -B "$WORK/no-gtest" -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON > "$WORK/no-gtest.log" 2>&1 ||
  { cat "$WORK/no-gtest.log"; fail "configure without GoogleTest"; }
grep -q "GoogleTest not found: the tests are not built" "$WORK/no-gtest.log" || fail "no word that the tests are left out"
[ ! -e "$WORK/no-gtest/tests/CTestTestfile.cmake" ] || fail "tests configured without GoogleTest"
rm -rf "$WORK/no-gtest"

prefix=$WORK/prefix
cmake --install "$ERC_BUILD" --prefix "$prefix" > "$WORK/install.log" || { cat "$WORK/install.log"; fail "install"; }
for f in bin/erc-experiment bin/erc-launch share/erc/presets.yaml share/erc/dds/erc_profiles.xml \
         share/erc/scenarios/safe-pentagon.yaml; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done

# What runs with the trees hidden: a script of its own, outside them (bash reads its script as
# it goes, and this one is in the source tree).
cat > "$WORK/hidden.sh" <<EOF
set -euo pipefail
# (A build tree inside the source tree is gone with it.)
for tree in "$ERC_TOP" "$ERC_BUILD"; do [ ! -d "\$tree" ] || mount -t tmpfs -o size=1m erc-hidden "\$tree"; done
[ ! -e "$ERC_TOP/deploy" ] && [ ! -e "$ERC_BUILD/bin" ] || { echo "FAIL: the trees are still there"; exit 1; }
"$prefix/bin/erc-experiment" --scenario "$prefix/share/erc/scenarios/safe-pentagon.yaml" --preset safe \
  --trials 2 --inprocess --out "$WORK/experiment" --quiet > "$WORK/table.md"
"$prefix/bin/erc-launch" "$prefix/share/erc/scenarios/safe-pentagon.yaml" --domain "$ERC_DOMAIN" \
  --summary "$WORK/summary.json" --quiet > "$WORK/launch.out" 2>&1
EOF
set +e
unshare -m bash "$WORK/hidden.sh"; rc=$?
set -e
cat "$WORK/table.md" "$WORK/launch.out" 2> /dev/null || true
[ $rc -eq 0 ] || fail "the installed programs, with the trees hidden: exit code $rc"
grep -q "safe-pentagon" "$WORK/table.md" || fail "the experiment's table names no scenario"
grep -Eq '\| 2/2 ' "$WORK/table.md" || fail "the experiment: not 2 of 2 trials succeeded"
[ "$(json "$WORK/summary.json" outcome)" = success ] || fail "the launched swarm did not succeed"
[ -e "$ERC_TOP/deploy" ] || fail "the source tree is hidden outside the namespace too"
assert_no_leftovers
echo PASS
