#!/usr/bin/env bash
# Installs what is missing (deploy/install-deps.sh: the build group and any GROUP given), then
# configures and builds the project in build/ (or $ERC_BUILD_DIR). With the test group the
# tests must be built; without it they are built when GoogleTest is there.
#   deploy/build.sh [GROUP...]      e.g. deploy/build.sh test
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${ERC_BUILD_DIR:-$top/build}
bash "$top/deploy/install-deps.sh" build "$@"
tests=()
for g in "$@"; do [ "$g" = test ] && tests=(-DERC_TESTS=ON); done
mkdir -p "$build"
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${tests[@]}" > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)"
