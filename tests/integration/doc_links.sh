#!/usr/bin/env bash
# Every relative link of README.md, CHANGELOG.md, the manual (docs/) and the folders' READMEs
# resolves to a file or folder of the repository, and every #anchor to a heading of its page;
# no page links outside the repository (doc_links.py says how).
source "$(dirname "$0")/lib.sh"
"$PY" "$(dirname "$0")/doc_links.py" "$ERC_TOP" || fail "broken links (above)"
echo PASS
