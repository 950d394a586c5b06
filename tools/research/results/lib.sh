# Shared by the scripts that make the documented results; source it first:
# source "$(dirname "$0")/lib.sh". Where the project (top), its programs (bin: $ERC_BIN_DIR, or
# the build's, $ERC_BUILD_DIR or build/) and the results' tables and figures (res, docs/results)
# are, and python3 with matplotlib, installed when missing (deploy/install-deps.sh build plot).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
bash "$top/deploy/install-deps.sh" build plot >&2
build=${ERC_BUILD_DIR:-$top/build}
bin=${ERC_BIN_DIR:-$build/bin}
res=$top/docs/results
py=/usr/bin/python3
