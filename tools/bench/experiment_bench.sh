#!/usr/bin/env bash
# Benchmark (not a test): erc-experiment's trials per minute, multi-process (every trial a real
# 1 world + 5 agents run over DDS) against in-process, on the same plan. Usage:
#   tools/bench/experiment_bench.sh [TRIALS_MULTIPROCESS] [TRIALS_INPROCESS]    (build first)
source "$(dirname "$0")/lib.sh"
mp=${1:-20} ip=${2:-500}
work_dir
plan=(--scenario "$top/deploy/scenarios/published-vshape.yaml" --controller erc --preset published --jitter 0.3 --quiet)
echo "plan: published-vshape, erc, start jitter 0.3 m, $(nproc) cores, --jobs $(nproc)"
"$build/bin/erc-experiment" "${plan[@]}" --trials "$mp" --out "$work/mp" --domain-base "${ERC_DOMAIN:-150}" 2>&1 > /dev/null | grep "trials run"
"$build/bin/erc-experiment" "${plan[@]}" --trials "$ip" --inprocess --out "$work/ip" 2>&1 > /dev/null | grep "trials run"
