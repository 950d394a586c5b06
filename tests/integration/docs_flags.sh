#!/usr/bin/env bash
# The manual documents every program's every long flag, and no flag a program does not have: each
# flag that a program's --help lists must be in the first column of an options table ("| option |")
# on that program's page (docs/programs/PROGRAM.md), and each flag in that first column must be in the
# program's --help (for erc-fault, the --help of the program or of one of its commands).
source "$(dirname "$0")/lib.sh"
DOCS=$ERC_TOP/docs/programs
declare -A help_of=(
  [erc-launch]="$ERC_BUILD/bin/erc-launch --help"
  [erc-world]="$ERC_BUILD/bin/erc-world --help"
  [erc-agent]="$ERC_BUILD/bin/erc-agent --help"
  [erc-monitor]="$ERC_BUILD/bin/erc-monitor --help"
  [erc-fault]="$ERC_BUILD/bin/erc-fault --help"
  [erc-experiment]="$ERC_BUILD/bin/erc-experiment --help"
  [erc-sim]="$ERC_BUILD/bin/erc-sim --help"
  [erc-fake-swarm]="$ERC_BUILD/bin/erc-fake-swarm --help"
  [erc-discovery]="$ERC_BUILD/bin/erc-discovery --help"
  [erc-rogue]="$ERC_BUILD/bin/erc-rogue --help"
  [erc-mapgen]="$ERC_BUILD/bin/erc-mapgen --help"
  [erc-mcap]="$ERC_BUILD/bin/erc-mcap --help"
  [erc_plot]="$PY $ERC_TOP/tools/research/plot/erc_plot.py --help"
)
# The options of erc-fault's commands (erc-fault link --help, ...) count as its own.
fault_commands="list partition heal link clear kill pause restart cut-host heal-host"
# Option lines only ("  --flag ARG  text", "  -h, --help  text"): not flags named in prose.
help_flags() { grep -oE '^ +(-[a-zA-Z], ?)?--[a-z][a-z0-9-]*' | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u; }
missing=() unknown=()
for program in "${!help_of[@]}"; do
  page=$DOCS/$program.md
  [ -f "$page" ] || fail "$program has no page $page"
  ${help_of[$program]} > "$WORK/help" 2>&1 || true
  flags=$(help_flags < "$WORK/help")
  [ -n "$flags" ] || fail "$program: no flags found in its --help"
  known=$flags
  if [ "$program" = erc-fault ]; then
    for c in $fault_commands; do "$ERC_BUILD/bin/erc-fault" "$c" --help 2>&1 | help_flags >> "$WORK/sub" || true; done
    known=$(printf '%s\n%s\n' "$flags" "$(cat "$WORK/sub")" | sort -u)
  fi
  # The first cells of the rows of the page's options tables (headed "| option |"): where its
  # options are documented.
  documented=$("$PY" - "$page" <<'PYEOF' | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u
import sys
in_table = False
for line in open(sys.argv[1]):
    if line.startswith("| option |"):
        in_table = True
    elif not line.startswith("|"):
        in_table = False
    elif in_table:
        print(line.split("|")[1])
PYEOF
)
  for flag in $flags; do
    [ "$flag" = --help ] && continue
    grep -qxF -- "$flag" <<< "$documented" || missing+=("$program $flag")
  done
  for flag in $documented; do
    grep -qxF -- "$flag" <<< "$known" || unknown+=("$program $flag")
  done
  echo "$program: $(echo $flags | wc -w) flags"
done
[ ${#missing[@]} -eq 0 ] || fail "docs/programs lacks: ${missing[*]}"
[ ${#unknown[@]} -eq 0 ] || fail "docs/programs documents flags the programs do not have: ${unknown[*]}"
echo PASS
