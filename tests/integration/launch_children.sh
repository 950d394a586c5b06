#!/usr/bin/env bash
# What erc-launch hands the processes it starts: numbers exactly as given (--time-scale 1e-7
# reaches the world as 1e-07, not as 6 decimals' 0.000000), and the log level passed on. The
# children are stand-ins (ERC_BIN_DIR) that record their arguments and scenario, then exit.
source "$(dirname "$0")/lib.sh"
isolate "$@"
mkdir -p "$WORK/bin"
for program in erc-world erc-agent; do
  cat > "$WORK/bin/$program" <<SH
#!/usr/bin/env bash
[ "\$1" = --list-controllers ] && { echo erc; exit 0; }
echo "\$*" >> "$WORK/$program.args"
cp "\$1" "$WORK/$program.yaml"
SH
  chmod +x "$WORK/bin/$program"
done
ERC_BIN_DIR=$WORK/bin "$LAUNCH" "$SCEN/paper-pentagon.yaml" --clock realtime --time-scale 1e-7 --pace 3e-7 \
  --domain "$ERC_DOMAIN" > "$WORK/out" 2>&1 || { cat "$WORK/out"; fail "erc-launch exited $?"; }
for program in erc-world erc-agent; do
  grep -qx "  time_scale: 1e-07" "$WORK/$program.yaml" || { grep time_scale "$WORK/$program.yaml"; fail "$program: time scale"; }
  grep -qx "  lockstep_pace: 3e-07" "$WORK/$program.yaml" || fail "$program: pace"
  grep -q -- "--log-level" "$WORK/$program.args" && fail "$program: a default log level was passed on"
done
[ "$(wc -l < "$WORK/erc-agent.args")" -eq 5 ] || fail "expected 5 agents"
rm -f "$WORK"/*.args
ERC_BIN_DIR=$WORK/bin "$LAUNCH" "$SCEN/paper-pentagon.yaml" --log-level debug --domain "$ERC_DOMAIN" > "$WORK/out" 2>&1 ||
  fail "erc-launch --log-level debug exited $?"
for program in erc-world erc-agent; do
  grep -q -- "--log-level debug" "$WORK/$program.args" || fail "$program: log level not passed on"
done
echo PASS
