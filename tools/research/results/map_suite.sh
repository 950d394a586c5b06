#!/usr/bin/env bash
# The narrow-space map suite (docs/results.md, Liveness in narrow spaces): 80 maps of each erc-mapgen family from seed 1
# (560 maps: 3-12 robots, pockets and bends 3-16; the paper's scenario as the base), each run in-process once per preset:
# the safe preset and its liveness ablations. Writes docs/results/map-suite.md (tables by
# preset, family and robot count) and prints it. The maps are drawn again each time; the same
# seeds give the same files, and a unit test pins them (tests/unit/tools/research/mapgen_test.cpp), so
# the suite stays fixed. The first and the last preset run again with 20 % loss and 100 +- 20 ms
# delay on every link. About 10 minutes on 2 cores.
# Usage: tools/research/results/map_suite.sh [--count N] [--seed S] [--out DIR] [--table FILE] [PRESET ...]
#   (build first; default presets: safe safe-no-fit-trigger safe-no-stall-escape safe-no-pocket-escape
#   safe-no-wait-past-narrow safe-no-liveness)
source "$(dirname "$0")/lib.sh"
count=80 seed=1 out=$top/runs/results/map-suite table=$res/map-suite.md
presets=()
while [ $# -gt 0 ]; do
  case $1 in
    --count) count=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --table) table=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    -*) echo "map_suite.sh: unknown option $1" >&2; exit 2 ;;
    *) presets+=("$1"); shift ;;
  esac
done
[ ${#presets[@]} -gt 0 ] || presets=(safe safe-no-fit-trigger safe-no-stall-escape safe-no-pocket-escape safe-no-wait-past-narrow
  safe-no-liveness)
rm -rf "$out"
mkdir -p "$out"
# The first five families with 3-12 robots, pockets and bends with 3-16 (maps.csv of both in one).
"$bin/erc-mapgen" --out "$out/maps" --base "$top/deploy/scenarios/paper-pentagon.yaml" --count "$count" --seed "$seed" \
  --families forest,funnel,angled,chain,forest_funnel
"$bin/erc-mapgen" --out "$out/maps-16" --base "$top/deploy/scenarios/paper-pentagon.yaml" --count "$count" --seed "$seed" \
  --families pocket,bends --robots 3-16
tail -n +2 "$out/maps-16/maps.csv" >> "$out/maps/maps.csv"
mv "$out"/maps-16/*.yaml "$out/maps/" && rm -r "$out/maps-16"
"$bin/erc-experiment" --scenario "$out"/maps/*.yaml --preset "${presets[@]}" --trials 1 --inprocess \
  --jobs "$(nproc)" --out "$out/runs" --quiet > /dev/null
# The first and last presets again with every robot-robot link losing 20 % and 100 +- 20 ms late.
faults=(--set 'faults.network[0].from=robots' 'faults.network[0].to=robots' 'faults.network[0].loss=0.2'
  'faults.network[0].delay_ms=100' 'faults.network[0].jitter_ms=20')
ends=("${presets[0]}")
[ ${#presets[@]} -gt 1 ] && ends+=("${presets[-1]}")
"$bin/erc-experiment" --scenario "$out"/maps/*.yaml --preset "${ends[@]}" --trials 1 \
  --inprocess "${faults[@]}" --jobs "$(nproc)" --out "$out/runs-faults" --quiet > /dev/null
"$py" - "$out" "$count" "$seed" "${presets[@]}" > "$table" <<'PYEOF'
import csv, json, statistics, sys
out, count, seed, presets = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
maps = {m["file"][:-5]: m for m in csv.DictReader(open(out + "/maps/maps.csv"))}
def read(runs):
    rows = []  # (map, preset, summary)
    for r in csv.DictReader(open("%s/%s/table.csv" % (out, runs))):
        s = json.load(open("%s/%s/trials/%s__erc__%s__000/summary.json" % (out, runs, r["scenario"], r["preset"])))
        rows.append((maps[r["scenario"]], r["preset"], s))
    return rows
rows, faulty = read("runs"), read("runs-faults")
def cells(group):
    reached = [s for m, p, s in group if s["outcome"] == "success"]
    stalled = sum(1 for m, p, s in group if s["outcome"] == "timeout")
    contact = sum(1 for m, p, s in group if s["collisions"])
    tt = "%.1f" % statistics.mean(s["travel_time_s"] for s in reached) if reached else "-"
    order = "%.3f" % statistics.mean(s["order_pairwise"] for s in reached) if reached else "-"
    return "%d | %d | %d | %d | %s | %s" % (len(group), len(reached), stalled, contact, tt, order)
head = " | maps | reached | stalled (timeout) | contact | travel time (s), reached | order (pairwise), reached |"
rule = "|---|---|---|---|---|---|---|"
print("Narrow-space map suite: %s maps per family from seed %s (`erc-mapgen`, base `paper-pentagon.yaml`), "
      "each run once in-process per preset (`tools/research/results/map_suite.sh`). A stall is a run that timed out "
      "(180 s) without contact.\n" % (count, seed))
print("| preset" + head); print(rule)
for p in presets:
    print("| %s | %s |" % (p, cells([x for x in rows if x[1] == p])))
for p in dict.fromkeys([presets[0], presets[-1]]):
    print("| %s, 20 %% loss, 100 ± 20 ms | %s |" % (p, cells([x for x in faulty if x[1] == p])))
print()
families = list(dict.fromkeys(m["family"] for m in maps.values()))  # as maps.csv lists them
for p in presets[:1] + presets[-1:] if len(presets) > 1 else presets:
    print("Preset `%s` by family and by robot count:\n" % p)
    print("| family" + head); print(rule)
    for f in families:
        group = [x for x in rows if x[1] == p and x[0]["family"] == f]
        if group:
            print("| %s | %s |" % (f, cells(group)))
    print()
    print("| robots" + head); print(rule)
    for n in range(1, 31):
        group = [x for x in rows if x[1] == p and int(x[0]["robots"]) == n]
        if group:
            print("| %d | %s |" % (n, cells(group)))
    print()
left = [(m, p) for m, p, s in rows if s["outcome"] != "success" and p == presets[0]]
if left:
    print("Not reached with `%s`: %s.\n" % (presets[0], ", ".join("%s (%s robots, gap %.2f m)" % (
        m["file"][:-5], m["robots"], float(m["gap_m"])) for m, p in left)))
PYEOF
# Pictures of a few maps (the default suite only): each with the first preset, two of them also
# with the last (the ablation of every liveness addition), one without the pocket escape, as they stalled.
if [ "$count" = 80 ] && [ "$seed" = 1 ] && [ -z "${MAP_SUITE_NO_FIGURES:-}" ]; then
  figures=$res/figures/map-suite
  rm -rf "$figures" && mkdir -p "$figures"
  picture() {  # MAP PRESET
    local trial=$out/runs/trials/$1__erc__$2__000
    [ -d "$trial" ] || return 0
    "$bin/erc-sim" "$trial/scenario.yaml" --record "$out/pictures/$1-$2" --quiet || true
    "$top/tools/research/plot/erc_plot.py" "$out/pictures/$1-$2" --only paths --dpi 70 --out "$out/pictures/$1-$2" > /dev/null
    cp "$out/pictures/$1-$2/paths.png" "$figures/$1-$2.png"
  }
  for m in funnel-1 angled-2 chain-38 forest-4 pocket-2; do picture "$m" "${presets[0]}"; done
  for m in funnel-1 angled-2; do picture "$m" "${presets[-1]}"; done
  picture pocket-2 safe-no-pocket-escape
fi
cat "$table"
