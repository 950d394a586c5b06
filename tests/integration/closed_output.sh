#!/usr/bin/env bash
# erc-launch writing into a pipe whose reader has gone (`erc-launch ... | head`) stops the whole
# swarm and leaves nothing running; SIGPIPE used to end the launcher alone, and the world and
# agents ran on without it.
source "$(dirname "$0")/lib.sh"
isolate "$@"
set +o pipefail
"$LAUNCH" "$SCEN/paper-pentagon.yaml" --domain "$ERC_DOMAIN" 2>&1 | true
assert_no_leftovers
echo PASS
