#!/usr/bin/env bash
# The README documents every program's every long flag: each flag that a program's --help
# lists must appear in that program's part of the README's "Programs" section (from its
# "### `PROGRAM`" heading to the next heading).
source "$(dirname "$0")/lib.sh"
README=$ERC_TOP/README.md
declare -A help_of=(
  [erc-launch]="$ERC_BUILD/bin/erc-launch --help"
  [erc-world]="$ERC_BUILD/bin/erc-world --help"
  [erc-agent]="$ERC_BUILD/bin/erc-agent --help"
  [erc-monitor]="$ERC_BUILD/bin/erc-monitor --help"
  [erc-experiment]="$ERC_BUILD/bin/erc-experiment --help"
  [erc-sim]="$ERC_BUILD/bin/erc-sim --help"
  [erc-fake-swarm]="$ERC_BUILD/bin/erc-fake-swarm --help"
  [erc-discovery]="$ERC_BUILD/bin/erc-discovery --help"
  [erc-rogue]="$ERC_BUILD/bin/erc-rogue --help"
  [erc-mapgen]="$ERC_BUILD/bin/erc-mapgen --help"
  [tools/research/plot/erc_plot.py]="$PY $ERC_TOP/tools/research/plot/erc_plot.py --help"
)
missing=()
for program in "${!help_of[@]}"; do
  ${help_of[$program]} > "$WORK/help" 2>&1 || true
  # Option lines only ("  --flag ARG  text", "  -h, --help  text"): not flags named in prose.
  flags=$(grep -oE '^ +(-[a-zA-Z], ?)?--[a-z][a-z0-9-]*' "$WORK/help" | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u)
  [ -n "$flags" ] || fail "$program: no flags found in its --help"
  # The program's part of the README.
  "$PY" - "$README" "$program" > "$WORK/part" <<'PYEOF' || fail "README has no '### \`$program\`' part"
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"^### `%s`.*?(?=^#)" % re.escape(sys.argv[2]), text + "\n#", re.S | re.M)
if not m:
    sys.exit(1)
print(m.group(0))
PYEOF
  for flag in $flags; do
    [ "$flag" = --help ] && continue
    grep -qE -- "(^|[^a-z0-9-])$flag([^a-z0-9-]|\$)" "$WORK/part" || missing+=("$program $flag")
  done
  echo "$program: $(echo $flags | wc -w) flags"
done
[ ${#missing[@]} -eq 0 ] || fail "README lacks: ${missing[*]}"
echo PASS
