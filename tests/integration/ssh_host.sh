#!/usr/bin/env bash
# One host of a three-host swarm reached through real ssh servers, each with its default limits:
# dropbear (port 22) and OpenSSH's sshd (port 2222) listening in host right's network namespace,
# a key pair and client settings made for this test in a mount namespace of its own (root's home
# overlaid, so nothing is written to the machine's). The launcher runs on host base and reaches
# the ssh host through one connection, to its part there. The lockstep recording equals the
# single-host one: on both servers, with the world and a discovery server on the ssh host (which
# writes it: the hosts share this file system), and with all 25 robots of open-25 on the ssh host
# (one accepted connection per run). Ctrl-C to the launcher (the world on base, on the ssh host,
# 25 agents there), a kill -9 of the launcher and a connection cut mid-run (nftables in host
# right, 25 agents there) leave nothing running on any host. An agent restarted there ends with
# the run; a secure swarm's ssh host holds only its own members' keys. Needs root, iproute2,
# nftables, dropbear, sshd and ssh: skipped without them.
source "$(dirname "$0")/lib.sh"
for tool in dropbear dropbearkey sshd ssh ssh-keygen unshare nft; do
  command -v "$tool" > /dev/null || { echo "SKIP: needs $tool"; exit 77; }
done
if [ -z "${ERC_SSH_MOUNTS:-}" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root"; exit 77; }
  export ERC_SSH_MOUNTS=1
  rm -rf "$WORK"  # the run inside makes its own; exec skips this one's trap
  exec unshare -m --propagation private bash "$0" "$@"
fi
source "$(dirname "$0")/three_hosts.sh"
user=$(id -un)
home=$(ssh_client_home "$WORK")
# OpenSSH's server in the same host, on a port of its own, reached by a name of the client's.
printf 'Host openssh-right\n  HostName 10.252.0.3\n  Port 2222\n' >> "$home/.ssh/config"
dropbearkey -t ed25519 -f "$WORK/host_key" > /dev/null 2>&1
ip netns exec "${hosts[2]}" dropbear -F -E -s -r "$WORK/host_key" -p 10.252.0.3:22 -P "$WORK/dropbear.pid" 2> "$WORK/dropbear.log" &
for _ in $(seq 50); do ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@10.252.0.3" true 2> /dev/null && break; sleep 0.1; done
ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@10.252.0.3" true || { cat "$WORK/dropbear.log"; fail "the ssh server does not answer"; }
# sshd with its compiled-in defaults (no configuration file: MaxStartups 10:30:100, MaxSessions
# 10), a host key of this test's; it logs each accepted connection. Its privilege separation
# directory is the one its package's service makes at boot.
ssh-keygen -q -t ed25519 -N '' -f "$WORK/sshd_host_key"
mkdir -p /run/sshd
ip netns exec "${hosts[2]}" "$(command -v sshd)" -D -e -f /dev/null -h "$WORK/sshd_host_key" -o ListenAddress=10.252.0.3:2222 \
  -o PidFile="$WORK/sshd.pid" 2> "$WORK/sshd.log" &
for _ in $(seq 50); do ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@openssh-right" true 2> /dev/null && break; sleep 0.1; done
ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@openssh-right" true || { cat "$WORK/sshd.log"; fail "OpenSSH's server does not answer"; }
# left_in NAMESPACE: its processes but the ssh servers and their sessions' own (named dropbear
# and sshd).
left_in() {
  local pid comm
  for pid in $(ip netns pids "$1"); do
    comm=$(cat "/proc/$pid/comm" 2> /dev/null) || continue
    [ "$comm" = dropbear ] || [ "$comm" = sshd ] || echo "$pid"
  done
}
# nothing_left_on WHEN NAMESPACE...: within 10 s, or $LEAVE_S (processes that were told to go,
# leaving).
nothing_left_on() {
  local when=$1 ns left
  shift
  for _ in $(seq $((${LEAVE_S:-10} * 10))); do
    left=$(for ns in "$@"; do left_in "$ns"; done)
    [ -z "$left" ] && return 0
    sleep 0.1
  done
  fail "processes left $when: $(ps -o pid=,args= -p "$(echo $left | tr ' ' ,)")"
}
left_on_ssh_host() { nothing_left_on "on the ssh host $1" "${hosts[2]}"; }
cat > "$WORK/ssh-hosts.yaml" << HOSTS
hosts:
  - {name: base, address: 10.252.0.1, run: local}
  - {name: left, address: 10.252.0.2, run: {netns: ${hosts[1]}}}
  - {name: right, address: 10.252.0.3, run: {ssh: $user@10.252.0.3}}
world: base
robots: {spread: [left, right]}
HOSTS
sed 's/^world: base/world: right/' "$WORK/ssh-hosts.yaml" > "$WORK/ssh-world.yaml"
on_base() { ip netns exec "${hosts[0]}" "$@"; }
on_base "$LAUNCH" "$SCEN/paper-pentagon.yaml" --domain "$ERC_DOMAIN" --record "$WORK/one" --quiet > "$WORK/one.out" 2>&1 ||
  [ $? -eq 1 ] || { cat "$WORK/one.out"; fail "the single-host run exited badly"; }
rc=$(status_of "$WORK/ssh.out" on_base "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/ssh-hosts.yaml" --domain "$ERC_DOMAIN" --record "$WORK/ssh" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with an ssh host exited with $rc"
cmp "$WORK/one/steps.csv" "$WORK/ssh/steps.csv" || fail "the run with an ssh host differs from the single-host one"
left_on_ssh_host "after the run"
echo "an ssh host: the same recording, nothing left there"
# The world and discovery server 0 on the ssh host: the server is stopped last, through ssh too.
rc=$(status_of "$WORK/server.out" on_base "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/ssh-world.yaml" --discovery server --domain "$ERC_DOMAIN" --record "$WORK/server" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with the world and a discovery server on the ssh host exited with $rc"
grep -q "^\[right\] erc-discovery 0: discovery server 0 of DDS domain $ERC_DOMAIN listening on 10.252.0.3:" "$WORK/server.out" || fail "server 0 not on the ssh host (or its line without the host's name)"
cmp "$WORK/one/steps.csv" "$WORK/server/steps.csv" || fail "the run with the world on the ssh host differs from the single-host one"
left_on_ssh_host "after the run with the world and a discovery server there"
echo "the world and a discovery server on the ssh host: the same recording, nothing left there"
# interrupted HOSTS SIGNAL EXPECTED_RC [SCENARIO]: a paced run (paper-pentagon), the signal to the
# launcher once the world runs.
interrupted() {
  # Not through on_base: $! must be the launcher (ip netns exec becomes it), not a subshell.
  ip netns exec "${hosts[0]}" "$LAUNCH" "${4:-$SCEN/paper-pentagon.yaml}" --hosts "$1" --domain "$ERC_DOMAIN" --pace 1 > "$WORK/out" 2>&1 &
  local launcher=$! rc=0 tmp
  wait_for_run_start
  # The launcher's temporary directory, where its children read the scenario.
  tmp=$(pgrep -af "erc-agent .* --domain $ERC_DOMAIN( |\$)" | grep -o "/tmp/erc-launch-[A-Za-z0-9]*" | head -1)
  [ -n "$tmp" ] || fail "no agent reads its scenario from the launcher's temporary directory"
  sleep 1
  kill "-$2" $launcher
  wait $launcher || rc=$?
  [ "$rc" -eq "$3" ] || { cat "$WORK/out"; fail "$(basename "$1"), SIG$2: the launcher exited with $rc, expected $3"; }
  nothing_left_on "after SIG$2 to the launcher ($(basename "$1"))" "${hosts[@]}"
  # A launcher that is interrupted removes it; one killed cannot, so the test does.
  if [ "$2" = KILL ]; then rm -rf "$tmp"; elif [ -e "$tmp" ]; then fail "SIG$2: the launcher left $tmp"; fi
}
interrupted "$WORK/ssh-hosts.yaml" INT 130
echo "Ctrl-C: nothing left on any host"
interrupted "$WORK/ssh-world.yaml" INT 130
echo "Ctrl-C with the world on the ssh host: nothing left on any host"
for hosts_file in ssh-hosts ssh-world; do
  interrupted "$WORK/$hosts_file.yaml" KILL 137
done
echo "kill -9 of the launcher, with the world on base or on the ssh host: nothing left on any host"

# An agent of the ssh host restarted by a process fault (realtime): its new process, started by
# its dying predecessor, is adopted by the launcher's part there, which reports its end and
# leaves nothing behind.
cat "$SCEN/safe-pentagon.yaml" - > "$WORK/restart.yaml" << 'YAML'
faults:
  processes:
    - {robot: 3, action: restart, at_s: 3, for_s: 2}
YAML
rc=$(status_of "$WORK/restart.out" on_base "$LAUNCH" "$WORK/restart.yaml" --hosts "$WORK/ssh-hosts.yaml" --clock realtime --time-scale 2 \
     --set time.limit_s=10 --domain "$ERC_DOMAIN" --quiet)
[ "$rc" -eq 1 ] || fail "the run with a restarted agent on the ssh host exited with $rc, expected 1 (the time limit)"
grep -q "erc-world: robot 3 has a new agent at t = " "$WORK/restart.out" || fail "robot 3's new agent on the ssh host was not heard"
grep -q "erc-agent 3 killed by signal 9 (Killed) (faults.processes)" "$WORK/restart.out" || fail "robot 3's first agent was not reported killed"
! grep -q "a restarted agent" "$WORK/restart.out" || fail "the restarted agent did not end well"
left_on_ssh_host "after an agent there was restarted"
echo "an agent restarted on the ssh host: adopted there, nothing left"

# OpenSSH's server: the same recording.
sed "s/ssh: $user@10.252.0.3/ssh: $user@openssh-right/" "$WORK/ssh-hosts.yaml" > "$WORK/openssh-hosts.yaml"
rc=$(status_of "$WORK/openssh.out" on_base "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$WORK/openssh-hosts.yaml" --domain "$ERC_DOMAIN" --record "$WORK/openssh" --quiet)
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "the run with an OpenSSH host exited with $rc"
cmp "$WORK/one/steps.csv" "$WORK/openssh/steps.csv" || fail "the run with an OpenSSH host differs from the single-host one"
left_on_ssh_host "after the run through OpenSSH"
echo "OpenSSH's server: the same recording, nothing left there"

# All 25 robots of open-25 on the ssh host, each server with its default limits (dropbear's 5
# unauthenticated connections per client address, OpenSSH's MaxStartups 10 and MaxSessions 10):
# the same recording as on one host, through one accepted connection per run.
many="$SCEN/open-25.yaml"
on_base "$LAUNCH" "$many" --set time.limit_s=5 --domain "$ERC_DOMAIN" --record "$WORK/many-one" --quiet > "$WORK/many-one.out" 2>&1 ||
  [ $? -eq 1 ] || { cat "$WORK/many-one.out"; fail "the single-host run of open-25 exited badly"; }
# accepted SERVER: the connections it has let in so far.
accepted() {
  if [ "$1" = dropbear ]; then grep -c "auth succeeded" "$WORK/dropbear.log" || true; else grep -c "Accepted publickey" "$WORK/sshd.log" || true; fi
}
for server in dropbear openssh; do
  destination=$user@10.252.0.3
  [ $server = openssh ] && destination=$user@openssh-right
  printf 'hosts:\n  - {name: base, address: 10.252.0.1, run: local}\n  - {name: right, address: 10.252.0.3, run: {ssh: %s}}\nworld: base\nrobots: {spread: [right]}\n' \
    "$destination" > "$WORK/many-$server.yaml"
  before=$(accepted $server)
  rc=$(status_of "$WORK/many-$server.out" on_base "$LAUNCH" "$many" --set time.limit_s=5 --hosts "$WORK/many-$server.yaml" --domain "$ERC_DOMAIN" \
       --record "$WORK/many-$server" --quiet)
  [ "$rc" -eq 1 ] || fail "25 agents on the $server host: the launcher exited with $rc, expected 1 (the time limit)"
  cmp "$WORK/many-one/steps.csv" "$WORK/many-$server/steps.csv" || fail "25 agents on the $server host: the recording differs from the single-host one"
  [ $(($(accepted $server) - before)) -eq 1 ] || fail "25 agents through $server: $(($(accepted $server) - before)) connections, expected 1"
  left_on_ssh_host "after 25 agents through $server"
  echo "25 agents on the ssh host ($server): the same recording, one connection, nothing left there"
done
interrupted "$WORK/many-dropbear.yaml" INT 130 "$many"
echo "Ctrl-C, 25 agents on the ssh host (dropbear): nothing left on any host"
interrupted "$WORK/many-openssh.yaml" KILL 137 "$many"
echo "kill -9 of the launcher, 25 agents on the ssh host (OpenSSH): nothing left on any host"

# The connection cut mid-run, without either end being told: every packet of host right dropped
# but on its loopback. The launcher's ssh gives up (no sign of life from the server), the run
# ends, and the part there, hearing nothing from its launcher, stops its 25 agents.
ip netns exec "${hosts[0]}" "$LAUNCH" "$many" --hosts "$WORK/many-openssh.yaml" --domain "$ERC_DOMAIN" --pace 1 > "$WORK/out" 2>&1 &
launcher=$!
wait_for_run_start
sleep 1
ip netns exec "${hosts[2]}" nft 'add table inet erc_test_cut ; add chain inet erc_test_cut input { type filter hook input priority 0 ; policy accept ; } ; add chain inet erc_test_cut output { type filter hook output priority 0 ; policy accept ; } ; add rule inet erc_test_cut input iifname != "lo" drop ; add rule inet erc_test_cut output oifname != "lo" drop'
rc=0
wait $launcher || rc=$?
cat "$WORK/out"
[ "$rc" -eq 1 ] || fail "the connection cut: the launcher exited with $rc, expected 1 (robots lost)"
grep -q "host right (ssh $user@openssh-right): the connection ended" "$WORK/out" || fail "the launcher did not say that the connection ended"
LEAVE_S=30 nothing_left_on "on the ssh host after its connection was cut" "${hosts[2]}"
nothing_left_on "on the launcher's host after the connection was cut" "${hosts[0]}"
ip netns exec "${hosts[2]}" nft delete table inet erc_test_cut
echo "a connection cut mid-run, 25 agents on the ssh host: nothing left on any host"

# A secure swarm whose ssh host has a file system of its own for the run: the launcher's
# temporary directory (TMPDIR) is a private tmpfs in the sessions of a third server (OpenSSH on
# port 2223). Each host holds every certificate and its own members' private keys only, private
# to the user; the ssh host's copy is gone after the run.
ERC_SIM=$SIM "$ERC_TOP/deploy/security/make-certs.sh" "$SCEN/paper-pentagon.yaml" "$WORK/certs" > /dev/null || fail "make-certs.sh failed"
mkdir -p "$WORK/run-tmp"
ip netns exec "${hosts[2]}" unshare -m --propagation private sh -c 'mount -t tmpfs -o mode=1777 tmpfs "$1" && shift && exec "$@"' sh \
  "$WORK/run-tmp" "$(command -v sshd)" -D -e -f /dev/null -h "$WORK/sshd_host_key" -o ListenAddress=10.252.0.3:2223 \
  -o PidFile="$WORK/sshd-private.pid" 2> "$WORK/sshd-private.log" &
printf 'Host private-right\n  HostName 10.252.0.3\n  Port 2223\n' >> "$home/.ssh/config"
for _ in $(seq 50); do ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@private-right" true 2> /dev/null && break; sleep 0.1; done
sed "s/ssh: $user@10.252.0.3/ssh: $user@private-right/" "$WORK/ssh-hosts.yaml" > "$WORK/private-hosts.yaml"
TMPDIR="$WORK/run-tmp" ip netns exec "${hosts[0]}" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --secure "$WORK/certs" --hosts "$WORK/private-hosts.yaml" \
  --domain "$ERC_DOMAIN" --pace 1 > "$WORK/out" 2>&1 &
launcher=$!
wait_for_run_start
part=$(pgrep -f "erc-launch --host-part $WORK/run-tmp/erc-launch-") || fail "no part of the launcher on the ssh host"
run_dir=$(tr '\0' ' ' < "/proc/$part/cmdline" | grep -o "$WORK/run-tmp/erc-launch-[A-Za-z0-9]*")
there() { nsenter -t "$part" -m "$@"; }
keys_there=$(there find "$run_dir/security" -name '*.key' -printf '%f %m\n' | sort | paste -sd, -)
[ "$keys_there" = "robot_3.key 600,robot_4.key 600" ] || fail "the ssh host holds these keys: $keys_there (expected robots 3 and 4's, private)"
certificates_there=$(there find "$run_dir/security" -name '*.pem' | wc -l)
[ "$certificates_there" -eq 9 ] || fail "the ssh host holds $certificates_there certificates, expected 9 (the CA's and 8 members')"
[ "$(there stat -c %a "$run_dir" "$run_dir/security")" = "$(printf '700\n700')" ] || fail "the run's directory on the ssh host is not private"
keys_here=$(find "$run_dir/security" -name '*.key' -printf '%f %m\n' | sort | paste -sd, -)
[ "$keys_here" = "robot_0.key 600,robot_1.key 600,robot_2.key 600,world.key 600" ] || fail "base and left hold these keys: $keys_here"
kill -INT $launcher
rc=0
wait $launcher || rc=$?
[ "$rc" -eq 130 ] || { cat "$WORK/out"; fail "the secure run over ssh: the launcher exited with $rc on Ctrl-C, expected 130"; }
left_on_ssh_host "after the secure run"
sshd_private=$(cat "$WORK/sshd-private.pid")
nsenter -t "$sshd_private" -m test ! -e "$run_dir" || fail "the run's copy on the ssh host was left behind"
echo "a secure swarm over an ssh host: each host its own members' keys, nothing left there"
echo PASS
