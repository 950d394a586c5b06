# Shared by the benchmarks; source it first: source "$(dirname "$0")/lib.sh". Where the project
# (top) and its build (build, or $ERC_BUILD_DIR) are, python3 (py), and what the benchmarks need,
# installed when missing (deploy/install-deps.sh build bench).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bash "$top/deploy/install-deps.sh" build bench >&2
build=${ERC_BUILD_DIR:-$top/build}
py=/usr/bin/python3

# work_dir [COMMAND]: a scratch folder, $work, removed at exit, after COMMAND (e.g. the end of a
# capture) has run.
work_dir() {
  work=$(mktemp -d /tmp/erc-bench-XXXXXX)
  trap "${1:+$1; }"'rm -rf "$work"' EXIT
}

# check_discovery VALUE: exits with the benchmark's error unless VALUE is one of erc-launch's
# --discovery choices.
check_discovery() {
  case $1 in auto | simple | server | single-server) ;; *)
    echo "$(basename "$0"): --discovery: expected auto, simple, server or single-server, found $1" >&2
    exit 2 ;;
  esac
}
