#!/usr/bin/env bash
# erc-plot: a recorded run (one with a collision) gives paths, order, modes and distances PNGs, a
# fake experiment table gives comparison.png, all real PNGs of a sensible size; with the arena's
# walls on, the distances and order it draws are the world's (metrics.csv, summary.json's
# minima), walls included; a malformed steps.csv, metrics.csv or scenario.yaml, or a missing
# input gives one line naming the file and exit code 2.
set -euo pipefail

: "${ERC_BUILD:?set by ctest}" "${ERC_TOP:?set by ctest}"
SIM=$ERC_BUILD/bin/erc-sim
PLOT=$ERC_TOP/tools/research/plot/erc_plot.py
PY=/usr/bin/python3
WORK=$(mktemp -d /tmp/erc-plots-XXXXXX)
trap 'rm -rf "$WORK"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

[ -x "$SIM" ] || fail "$SIM is missing"
[ -x "$PLOT" ] || fail "$PLOT is missing or not executable"
"$PY" -c 'import matplotlib, numpy, yaml' 2> /dev/null || fail "$PY lacks matplotlib, numpy or yaml (apt-get install python3-matplotlib python3-yaml)"

# check_png FILE: exists, non-empty, PNG signature, IHDR width >= 600 and height >= 300 px.
check_png() {
  local f=$1 magic w h
  [ -s "$f" ] || fail "$f missing or empty"
  magic=$(od -An -tx1 -N8 "$f" | tr -d ' \n')
  [ "$magic" = 89504e470d0a1a0a ] || fail "$f is not a PNG (starts with $magic)"
  [ "$(od -An -c -j12 -N4 "$f" | tr -d ' \n')" = IHDR ] || fail "$f has no IHDR chunk first"
  w=$(od -An -tu1 -j16 -N4 "$f" | awk '{print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4}')
  h=$(od -An -tu1 -j20 -N4 "$f" | awk '{print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4}')
  [ "$w" -ge 600 ] && [ "$w" -le 8000 ] || fail "$f: width $w px"
  [ "$h" -ge 300 ] && [ "$h" -le 8000 ] || fail "$f: height $h px"
  echo "ok $(basename "$f") ${w}x${h} $(wc -c < "$f") bytes"
}

# expect_error OUTFILE SUBSTRING: exit 2 was seen; stderr is one line 'erc-plot: ...SUBSTRING...'.
expect_error() {
  local rc=$1 err=$2 what=$3
  cat "$err"
  [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2"
  [ "$(wc -l < "$err")" -eq 1 ] || fail "expected one line on stderr, got $(wc -l < "$err")"
  grep -q "^erc-plot: .*$what" "$err" || fail "the message does not name $what"
}

# 1. A run that ends in a collision (exit code 1 from erc-sim).
set +e
"$SIM" "$ERC_TOP/deploy/scenarios/paper-pentagon.yaml" --record "$WORK/run" --quiet
rc=$?
set -e
[ $rc -eq 0 ] || [ $rc -eq 1 ] || fail "erc-sim exited with $rc"
for f in steps.csv metrics.csv summary.json scenario.yaml; do [ -s "$WORK/run/$f" ] || fail "run has no $f"; done

start=$(date +%s.%N)
"$PLOT" "$WORK/run" --out "$WORK/figs" > "$WORK/out"
took=$("$PY" -c 'import sys, time; print("%.1f" % (time.time() - float(sys.argv[1])))' "$start")
cat "$WORK/out"
echo "plotted the run in $took s"
for name in paths order modes distances; do
  check_png "$WORK/figs/$name.png"
  grep -qx "$WORK/figs/$name.png" "$WORK/out" || fail "$name.png not printed"
done
[ "$(wc -l < "$WORK/out")" -eq 4 ] || fail "expected 4 paths printed"
[ ! -e "$WORK/run/paths.png" ] || fail "--out ignored: wrote into the run directory"
"$PY" -c 'import sys; sys.exit(0 if float(sys.argv[1]) < 30 else 1)' "$took" || fail "took $took s"

# Default output directory is the input; SVG on request.
"$PLOT" "$WORK/run" --format svg --only paths > "$WORK/out-svg"
grep -qx "$WORK/run/paths.svg" "$WORK/out-svg" || fail "svg path not printed"
grep -q "<svg" "$WORK/run/paths.svg" || fail "paths.svg is not SVG"

# 2. The arena's edges as walls: what distances.png and order.png draw is the world's record.
set +e
"$SIM" "$ERC_TOP/deploy/scenarios/paper-pentagon.yaml" --set map.arena.walls=true --record "$WORK/walls" --quiet
rc=$?
set -e
[ $rc -eq 0 ] || [ $rc -eq 1 ] || fail "erc-sim (walls) exited with $rc"
"$PLOT" "$WORK/walls" --out "$WORK/walls-figs" --dump-series > "$WORK/out-walls"
for name in paths order modes distances; do check_png "$WORK/walls-figs/$name.png"; done
"$PY" - "$WORK/walls" "$WORK/walls-figs" << 'EOF'
import csv, json, math, sys
run, figs = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(f"{run}/metrics.csv")))
summary = json.load(open(f"{run}/summary.json"))
def column(name, first=0):
    return [None if r[name] == "null" else float(r[name]) for r in rows[first:]]
def fail(what):
    sys.exit(f"FAIL: {what}")
drawn = json.load(open(f"{figs}/distances.series.json"))
for key in ("min_robot_distance_m", "min_obstacle_clearance_m"):
    if drawn[key]["x"] != column("t_s") or drawn[key]["y"] != column(key):
        fail(f"distances.png: the {key} curve is not metrics.csv's")
    if min(drawn[key]["y"]) != summary[key]:
        fail(f"distances.png: min {key} {min(drawn[key]['y'])!r} != summary.json's {summary[key]!r}")
walls = sum(r["nearest_obstacle"].startswith("arena-") for r in rows)
if walls == 0:
    fail("no step with an arena wall as the nearest obstacle: the walls case is not exercised")
order = json.load(open(f"{figs}/order.series.json"))
for key in ("order_polarization", "order_pairwise"):
    y = order[key]["y"]
    if y != column(key, 1):
        fail(f"order.png: the {key} curve is not metrics.csv's (steps 1..K)")
    if abs(sum(y) / len(y) - summary[key]) > 1e-12:
        fail(f"order.png: mean {key} {sum(y) / len(y)!r} != summary.json's {summary[key]!r}")
print(f"walls: {len(rows)} steps drawn as recorded, an arena wall nearest at {walls} of them, "
      f"min clearance {summary['min_obstacle_clearance_m']:.4f} m")
EOF

# 3. A fake experiment table: one group without successes (empty metrics).
mkdir -p "$WORK/exp/trials"
cat > "$WORK/exp/table.csv" << 'EOF'
scenario,controller,preset,trials,successes,collisions,timeouts,success_rate,ci_low,ci_high,order_mean,order_sd,travel_time_mean,travel_time_sd,energy_mean,energy_sd,mean_speed_paper_mean,mean_speed_paper_sd,min_robot_distance_mean,min_clearance_mean
paper-pentagon,erc,paper,10,7,3,0,0.7,0.3968,0.8922,0.925,0.012,28.1,1.4,6900,350,1.28,0.05,0.63,0.41
paper-pentagon,apf,paper,10,0,8,2,0,0,0.2775,,,,,,,,,,
forest-pentagon,erc,paper,10,10,0,0,1,0.7225,1,0.95,0.005,40.2,0.8,4100,120,0.9,0.02,0.8,0.6
forest-pentagon,apf,paper,10,9,1,0,0.9,0.5958,0.9821,0.954,0.004,47.7,1.1,3650,90,0.61,0.02,0.81,0.65
EOF
"$PLOT" "$WORK/exp" > "$WORK/out-exp"
cat "$WORK/out-exp"
check_png "$WORK/exp/comparison.png"
grep -qx "$WORK/exp/comparison.png" "$WORK/out-exp" || fail "comparison.png not printed"

# 4. A malformed steps.csv: one line naming the file, exit code 2, nothing written.
mkdir -p "$WORK/bad"
cp "$WORK/run/summary.json" "$WORK/run/scenario.yaml" "$WORK/bad/"
head -n 20 "$WORK/run/steps.csv" > "$WORK/bad/steps.csv"
sed -i '7s/^\([^,]*,[^,]*,[^,]*\),[^,]*/\1,not-a-number/' "$WORK/bad/steps.csv"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/steps.csv"
[ -z "$(ls "$WORK/bad"/*.png 2> /dev/null)" ] || fail "figures written for a malformed input"

printf 'robot,step,t\n0,0,0\n' > "$WORK/bad/steps.csv"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/steps.csv"

# A metrics.csv that does not match steps.csv, a scenario.yaml that is not YAML.
cp "$WORK/run/steps.csv" "$WORK/run/metrics.csv" "$WORK/bad/"
sed -i '$d' "$WORK/bad/metrics.csv"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/metrics.csv: .* rows, expected"
cp "$WORK/run/metrics.csv" "$WORK/bad/"
printf 'name: x\nmap: {arena: [1, 2\n' > "$WORK/bad/scenario.yaml"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/scenario.yaml:3: not valid YAML"
grep -v '^  arena:' "$WORK/run/scenario.yaml" > "$WORK/bad/scenario.yaml"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/scenario.yaml: not a scenario the runtime wrote (KeyError: 'arena')"
cp "$WORK/run/scenario.yaml" "$WORK/bad/"

# A missing input directory, a missing summary and a recording without metrics.csv.
set +e
"$PLOT" "$WORK/nothing-here" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/nothing-here"
cp "$WORK/run/steps.csv" "$WORK/bad/steps.csv"
rm "$WORK/bad/summary.json"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/summary.json"
cp "$WORK/run/summary.json" "$WORK/bad/"
rm "$WORK/bad/metrics.csv"
set +e
"$PLOT" "$WORK/bad" > /dev/null 2> "$WORK/err"; rc=$?
set -e
expect_error $rc "$WORK/err" "$WORK/bad/metrics.csv: missing"

echo PASS
