#!/usr/bin/env bash
# Configures and builds, with clang, the unit tests under AddressSanitizer and UBSan and the
# libFuzzer harnesses of tests/fuzz in build-sanitize/ (or $ERC_SANITIZE_BUILD_DIR). Run by
# deploy/run-tests.sh after the main build; installs nothing (deploy/build.sh test does).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_SANITIZE_BUILD_DIR:-$top/build-sanitize}
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DERC_SANITIZE=ON -DERC_FUZZ=ON -DERC_TESTS=ON \
  > "$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)" --target unit_tests fuzz_scenario fuzz_override fuzz_hosts fuzz_faults fuzz_wire
