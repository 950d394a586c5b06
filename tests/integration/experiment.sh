#!/usr/bin/env bash
# A small experiment end to end: multi-process trials on 2 jobs give the same table as the
# in-process runner; a second run resumes every trial; the published preset reproduces the
# published implementation's ERC rows on fixed starts; bad input exits 2.
source "$(dirname "$0")/lib.sh"
isolate "$@"
EXP=$ERC_BUILD/bin/erc-experiment
common=(--scenario "$SCEN/paper-pentagon.yaml" --controller erc iapf --preset paper published --trials 3 --jitter 0.3 --seed 7)
"$EXP" "${common[@]}" --jobs 2 --domain-base "$ERC_DOMAIN" --out "$WORK/mp" --quiet > "$WORK/mp.md" || fail "multi-process experiment exited $?"
"$EXP" "${common[@]}" --inprocess --out "$WORK/ip" --quiet > /dev/null || fail "in-process experiment exited $?"
cat "$WORK/mp.md"
[ "$(ls "$WORK/mp/trials" | wc -l)" -eq 12 ] || fail "expected 12 trial folders"
# Same trials, same outcomes and metrics, whichever runner (the wall time is not in the table).
cmp "$WORK/mp/table.csv" "$WORK/ip/table.csv" || { diff "$WORK/mp/table.csv" "$WORK/ip/table.csv"; fail "tables differ"; }
"$PY" - "$WORK/mp/table.csv" <<'PYEOF' || fail "table content"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, len(rows)
for r in rows:
    for k in ("scenario", "controller", "preset", "trials", "successes", "collisions", "timeouts", "order_mean", "travel_time_mean", "energy_mean"):
        assert k in r, k
    n = int(r["trials"]); s = int(r["successes"])
    assert n == 3 and 0 <= s <= n
    assert s + int(r["collisions"]) + int(r["timeouts"]) + int(r["agent_lost"]) + int(r["errors"]) == n
    assert float(r["ci_low"]) <= s / n <= float(r["ci_high"])
    assert (r["order_mean"] == "") == (s == 0)
print("table rows:", [(r["controller"], r["preset"], r["successes"]) for r in rows])
PYEOF
grep -q "| paper-pentagon | erc | paper |" "$WORK/mp/table.md" || fail "table.md row"
# Resume: nothing left to run, same table.
"$EXP" "${common[@]}" --jobs 2 --domain-base "$ERC_DOMAIN" --out "$WORK/mp" --quiet > /dev/null 2> "$WORK/resume.err" || fail "resume exited $?"
grep -q "0 trials run .* 12 resumed" "$WORK/resume.err" || { cat "$WORK/resume.err"; fail "not resumed"; }
cmp "$WORK/mp/table.csv" "$WORK/ip/table.csv" || fail "resumed table differs"
# The published implementation's rows, on fixed starts, multi-process.
"$EXP" --scenario "$SCEN/paper-vshape.yaml" "$SCEN/paper-pentagon.yaml" --controller erc --preset published-sequential \
  --trials 1 --jobs 2 --domain-base "$ERC_DOMAIN" --out "$WORK/pub" --quiet > /dev/null || fail "published experiment"
"$PY" - "$WORK/pub/table.csv" <<'PYEOF' || fail "published rows"
import csv, sys
want = {"paper-vshape": (35.70, 0.9596, 0.9519, 6232.9), "paper-pentagon": (35.50, 0.9417, 0.9773, 7001.6)}
for r in csv.DictReader(open(sys.argv[1])):
    t, o, v, e = want[r["scenario"]]
    got = (float(r["travel_time_mean"]), float(r["order_mean"]), float(r["mean_speed_paper_mean"]), float(r["energy_mean"]))
    print(r["scenario"], got)
    assert r["successes"] == "1"
    assert abs(got[0] - t) < 1e-9 and abs(got[1] - o) < 5e-5 and abs(got[2] - v) < 5e-5 and abs(got[3] - e) < 0.05
PYEOF
set +e
"$EXP" --scenario "$SCEN/paper-pentagon.yaml" --preset nonsense --trials 1 --out "$WORK/bad" > "$WORK/bad.out" 2>&1; rc=$?
set -e
cat "$WORK/bad.out"
[ $rc -eq 2 ] || fail "bad preset exited $rc"
grep -q "expected one of paper, published, published-sequential" "$WORK/bad.out" || fail "bad preset message"
assert_no_leftovers
echo PASS
