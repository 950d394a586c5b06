#!/usr/bin/env bash
# The distributed lockstep run with the published-implementation options reproduces the
# published implementation's ERC figures (docs/paper-reference.md, the published re-run).
source "$(dirname "$0")/lib.sh"
isolate "$@"
check() {  # scenario steps order energy
  local s=$WORK/$1.json
  "$LAUNCH" "$SCEN/$1.yaml" --update sequential --domain "$ERC_DOMAIN" --summary "$s" --quiet > "$WORK/$1.out" ||
    { cat "$WORK/$1.out"; fail "$1: erc-launch exited $?"; }
  cat "$WORK/$1.out"
  [ "$(json "$s" outcome)" = success ] || fail "$1: outcome $(json "$s" outcome)"
  [ "$(json "$s" steps)" = "$2" ] || fail "$1: steps $(json "$s" steps), expected $2"
  "$PY" - "$s" "$3" "$4" <<'PYEOF' || fail "$1: metrics off"
import json, sys
s = json.load(open(sys.argv[1])); order, energy = float(sys.argv[2]), float(sys.argv[3])
ok = abs(s["order_polarization"] - order) <= 0.001 and abs(s["energy_paper"] - energy) <= 0.01 * energy
print("order %.4f (want %.4f +- 0.001), energy %.1f (want %.1f +- 1 %%)" % (s["order_polarization"], order, s["energy_paper"], energy))
sys.exit(0 if ok else 1)
PYEOF
  [ "$(json "$s" collisions)" = "[]" ] || fail "$1: collisions"
}
check published-vshape 714 0.9596 6232.9
check published-pentagon 710 0.9417 7001.6
assert_no_leftovers
echo PASS
