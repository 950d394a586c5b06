#!/usr/bin/env bash
# Regenerates the documented results: tables in docs/results/ (and copied into the manual's pages,
# docs/results.md and docs/faults.md, between their <!-- results:NAME --> markers), figures in
# docs/results/figures/, runs in runs/results/.
# In-process trials for the large sweeps (the in-process runner equals the distributed lockstep
# run bit for bit; the experiment test checks it), real multi-process runs for the safe rows.
# About 25 minutes on 2 cores. Usage: tools/research/results/make_results.sh   (build first)
source "$(dirname "$0")/lib.sh"
out=$top/runs/results
exp=$bin/erc-experiment
scen=$top/deploy/scenarios
shapes=("$scen/paper-pentagon.yaml" "$scen/paper-vshape.yaml")
mkdir -p "$out" "$res"

echo "1/10 published implementation, fixed starts, multi-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset published-sequential --trials 1 --out "$out/published" --quiet > "$res/published.md"
echo "2/10 ERC presets and ablations, 100 trials, +-0.3 m jitter, in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper published safe safe-no-speed-cap safe-no-approach-only safe-no-brake-alert safe-at-1mps \
  --trials 100 --jitter 0.3 --inprocess --out "$out/erc-jitter" --quiet > "$res/erc-jitter.md"
echo "3/10 APF and IAPF on the same trials, in-process"
"$exp" --scenario "${shapes[@]}" --controller apf iapf --preset paper --trials 100 --jitter 0.3 --inprocess --out "$out/baselines-jitter" --quiet > "$res/baselines-jitter.md"
echo "4/10 random starts, with and without the slot agreement, in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper safe safe-slots --trials 100 --random-starts --inprocess --out "$out/erc-random" --quiet > "$res/erc-random.md"
echo "5/10 the safe preset, 100 trials per shape, multi-process (1 world + 5 agents over DDS each)"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe --trials 100 --jitter 0.3 --jobs "$(nproc)" --out "$out/safe-multiprocess" --quiet > "$res/safe-multiprocess.md"
echo "6/10 the safe presets on 500 other trials (seed 2; the presets were chosen on seed 1), in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-slots --trials 500 --jitter 0.3 --seed 2 --inprocess --out "$out/safe-check-jitter" --quiet > "$res/safe-check-jitter.md"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe safe-slots --trials 500 --random-starts --seed 2 --inprocess --out "$out/safe-check-random" --quiet > "$res/safe-check-random.md"
echo "7/10 the arena's edges as walls (no way around the passage), in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper safe safe-slots --trials 100 --jitter 0.3 --set map.arena.walls=true --inprocess --out "$out/walls-jitter" --quiet > "$res/walls-jitter.md"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper safe safe-slots --trials 100 --random-starts --set map.arena.walls=true --inprocess --out "$out/walls-random" --quiet > "$res/walls-random.md"
echo "8/10 the fault sweep, partitions, process faults (fault_sweep.sh), the tracking ablation (tracked_bodies.sh), in-process"
"$top/tools/research/results/fault_sweep.sh" "$out" > /dev/null
"$top/tools/research/results/tracked_bodies.sh" "$out" > /dev/null
echo "9/10 the narrow-space map suite, seed 1 and seed 1001 (map_suite.sh), and the pocket escape (pocket_escape.sh), in-process"
"$top/tools/research/results/map_suite.sh" --out "$out/map-suite" > /dev/null
"$top/tools/research/results/map_suite.sh" --seed 1001 --out "$out/map-suite-1001" --table "$res/map-suite-seed1001.md" safe safe-no-liveness > /dev/null
"$top/tools/research/results/pocket_escape.sh" > /dev/null
echo "10/10 figures"
"$bin/erc-sim" "$scen/safe-pentagon.yaml" --record "$out/safe-pentagon-run" --quiet
"$bin/erc-sim" "$scen/paper-pentagon.yaml" --record "$out/paper-pentagon-run" --quiet || true
"$top/tools/research/plot/erc_plot.py" "$out/erc-jitter" "$out/baselines-jitter" "$out/safe-pentagon-run" "$out/paper-pentagon-run" --out "$res/figures" > /dev/null
"$top/tools/research/plot/erc_plot.py" "$out/fault-sweep" --only sweep --out "$res/figures/fault-sweep" > /dev/null
# Each <!-- results:NAME --> ... <!-- /results --> block of a page of the manual gets docs/results/NAME.md.
python3 - "$top/docs" "$res" <<'PYEOF'
import pathlib, re, sys
docs, res = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
def table(m):
    name = m.group(1)
    return "<!-- results:%s -->\n%s<!-- /results -->" % (name, (res / (name + ".md")).read_text())
for page in sorted(docs.glob("*.md")):
    text, n = re.subn(r"<!-- results:([\w-]+) -->\n.*?<!-- /results -->", table, page.read_text(), flags=re.S)
    if n:
        page.write_text(text)
        print("docs/%s: %d tables" % (page.name, n))
PYEOF
ls "$res"/*.md "$res"/figures/*/*.png
