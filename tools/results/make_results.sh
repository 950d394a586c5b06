#!/usr/bin/env bash
# Regenerates the README's results: tables and figures in tools/results/, runs in runs/results/.
# In-process trials for the large sweeps (the in-process runner equals the distributed lockstep
# run bit for bit; the experiment test checks it), real multi-process runs for the safe rows.
# About 10 minutes on 2 cores. Usage: tools/results/make_results.sh   (build first)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
out=$top/runs/results
res=$top/tools/results
exp=$build/tools/erc-experiment
scen=$top/deploy/scenarios
shapes=("$scen/paper-pentagon.yaml" "$scen/paper-vshape.yaml")
mkdir -p "$out" "$res"

echo "1/6 published implementation, fixed starts, multi-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset published-sequential --trials 1 --out "$out/published" --quiet > "$res/published.md"
echo "2/6 ERC presets and ablations, 100 trials, +-0.3 m jitter, in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper published safe safe-no-speed-cap safe-no-approach-only safe-no-brake-alert \
  --trials 100 --jitter 0.3 --inprocess --out "$out/erc-jitter" --quiet > "$res/erc-jitter.md"
echo "3/6 APF and IAPF on the same trials, in-process"
"$exp" --scenario "${shapes[@]}" --controller apf iapf --preset paper --trials 100 --jitter 0.3 --inprocess --out "$out/baselines-jitter" --quiet > "$res/baselines-jitter.md"
echo "4/6 random starts, with and without the slot agreement, in-process"
"$exp" --scenario "${shapes[@]}" --controller erc --preset paper safe safe-slots --trials 100 --random-starts --inprocess --out "$out/erc-random" --quiet > "$res/erc-random.md"
echo "5/6 the safe preset, 100 trials per shape, multi-process (1 world + 5 agents over DDS each)"
"$exp" --scenario "${shapes[@]}" --controller erc --preset safe --trials 100 --jitter 0.3 --jobs "$(nproc)" --out "$out/safe-multiprocess" --quiet > "$res/safe-multiprocess.md"
echo "6/6 figures"
"$build/tools/erc-sim" "$scen/safe-pentagon.yaml" --record "$out/safe-pentagon-run" --quiet
"$build/tools/erc-sim" "$scen/paper-pentagon.yaml" --record "$out/paper-pentagon-run" --quiet || true
"$top/tools/plot/erc_plot.py" "$out/erc-jitter" "$out/baselines-jitter" "$out/safe-pentagon-run" "$out/paper-pentagon-run" --out "$res/figures" > /dev/null
ls "$res"/*.md "$res"/figures/*/*.png
