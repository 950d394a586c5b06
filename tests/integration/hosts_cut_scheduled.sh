#!/usr/bin/env bash
# Host faults from the scenario (faults.hosts): erc-launch --hosts carries out a cut-off of host
# right from t = 4 s to t = 16 s of a realtime swarm on three hosts (network namespaces), 6 s of
# wall time at time scale 2: longer than run.agent_timeout_s, shorter than twice it. The summary
# records the cut-off and the heal with the robots of that host at about their times, loses
# exactly those robots during the cut and takes them back after it; no rule and no process is
# left. Bad host faults are refused before anything starts. Needs root and nftables.
source "$(dirname "$0")/lib.sh"
command -v nft > /dev/null || { echo "SKIP: needs nftables (nft)"; exit 77; }
source "$(dirname "$0")/three_hosts.sh"
launch() { "$LAUNCH" "$SCEN/safe-pentagon.yaml" --clock realtime --time-scale 2 --domain "$ERC_DOMAIN" "$@"; }

# Refused before anything starts: exit 2, the reason named.
refused() {  # EXPECTED-TEXT ARGS...
  local expected=$1 rc
  shift
  rc=$(status_of "$WORK/bad.out" launch "$@")
  [ "$rc" -eq 2 ] || fail "expected exit 2 for $*, got $rc"
  grep -qF "$expected" "$WORK/bad.out" || fail "expected \"$expected\" for $*"
  assert_hosts_empty "after a refused start"
}
refused "faults.hosts cuts hosts of a swarm on several hosts: give --hosts FILE" --set "faults.hosts=[{host: right, at_s: 4}]"
refused "faults.hosts[0].host: " --hosts "$WORK/hosts.yaml" --set "faults.hosts=[{host: middle, at_s: 4}]"
refused "host right is cut off by faults.hosts[0] meanwhile" --hosts "$WORK/hosts.yaml" \
  --set "faults.hosts=[{host: right, at_s: 4, until_s: 10}, {host: right, at_s: 8}]"
refused "faults.hosts cuts every host" --hosts "$WORK/hosts.yaml" \
  --set "faults.hosts=[{host: base, at_s: 2}, {host: left, at_s: 4}, {host: right, at_s: 6}]"

launch --hosts "$WORK/hosts.yaml" --set "faults.hosts=[{host: right, at_s: 4, until_s: 16}]" \
  --summary "$WORK/s.json" --quiet > "$WORK/run.out" 2>&1 || true
cat "$WORK/run.out"
[ -s "$WORK/s.json" ] || fail "no summary"
# Acted on within a few of the world's status messages (50 a second of wall time, 0.04 s of
# simulated time at time scale 2) and the swarm's acknowledgement after its time.
"$PY" "$(dirname "$0")/cut_report.py" "$WORK/s.json" --window 4 4.5 16 16.5 ||
  fail "the summary does not report the scheduled cut-off as it happened"
assert_hosts_empty "after the run"
ip netns exec "${hosts[2]}" nft list tables | grep -q erc_cut && fail "the cut-off rules were left in host right's namespace"

# A cut-off that lasts to the end of the run is removed when the run ends.
launch --hosts "$WORK/hosts.yaml" --set "faults.hosts=[{host: right, at_s: 2}]" --set time.limit_s=6 \
  --summary "$WORK/s2.json" --quiet > "$WORK/run2.out" 2>&1 || true
cat "$WORK/run2.out"
grep -q "host right: its cut-off (faults.hosts) removed at the end of the run" "$WORK/run2.out" ||
  fail "the launcher did not say it removed the cut-off at the end"
ip netns exec "${hosts[2]}" nft list tables | grep -q erc_cut && fail "a cut-off to the end of the run was left in place"
assert_hosts_empty "after the second run"
echo PASS
