#!/usr/bin/env bash
# Builds, then runs the whole test suite (unit and multi-process integration tests) with ctest;
# then the unit tests again under AddressSanitizer and UBSan, and every fuzzing harness for a
# short while, from a second build with clang (deploy/build-sanitize.sh).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
sanitize=${ERC_SANITIZE_BUILD_DIR:-$top/build-sanitize}
bash "$top/deploy/build.sh" test
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
ERC_SANITIZE_BUILD_DIR=$sanitize bash "$top/deploy/build-sanitize.sh"
ctest --test-dir "$sanitize" --output-on-failure -j "$(nproc)" --timeout 600 -E '^integration\.'
