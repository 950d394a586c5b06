#!/usr/bin/env bash
# Builds, then runs the whole test suite (unit and multi-process integration tests) with ctest.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
bash "$top/deploy/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
