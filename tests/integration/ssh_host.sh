#!/usr/bin/env bash
# One host of a three-host swarm reached through a real ssh server: dropbear listening in host
# right's network namespace, a key pair and client settings made for this test in a mount
# namespace of its own (root's home overlaid, so nothing is written to the machine's). The
# launcher runs on host base. The lockstep recording equals the single-host one, also with the
# world and a discovery server on the ssh host (which writes it: the hosts share this file
# system); Ctrl-C to the launcher, with the world on base or on the ssh host, leaves nothing
# running on the ssh host, and a kill -9 of the launcher nothing on any host. Needs root,
# iproute2, dropbear and ssh: skipped without them.
source "$(dirname "$0")/lib.sh"
for tool in dropbear dropbearkey ssh ssh-keygen unshare; do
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
# ssh finds its keys and settings in the home directory of the password database, not $HOME.
home=$(getent passwd "$user" | cut -d: -f6)
mkdir -p "$WORK/home-upper" "$WORK/home-work"
mount -t overlay overlay -o "lowerdir=$home,upperdir=$WORK/home-upper,workdir=$WORK/home-work" "$home"
mkdir -p -m 700 "$home/.ssh"
ssh-keygen -q -t ed25519 -N '' -f "$WORK/id_ed25519"
cp "$WORK/id_ed25519.pub" "$home/.ssh/authorized_keys"
printf 'IdentityFile %s\nIdentitiesOnly yes\nStrictHostKeyChecking no\nUserKnownHostsFile /dev/null\nLogLevel ERROR\n' \
  "$WORK/id_ed25519" > "$home/.ssh/config"
dropbearkey -t ed25519 -f "$WORK/host_key" > /dev/null 2>&1
ip netns exec "${hosts[2]}" dropbear -F -E -s -r "$WORK/host_key" -p 10.252.0.3:22 -P "$WORK/dropbear.pid" 2> "$WORK/dropbear.log" &
for _ in $(seq 50); do ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@10.252.0.3" true 2> /dev/null && break; sleep 0.1; done
ip netns exec "${hosts[1]}" ssh -o BatchMode=yes "$user@10.252.0.3" true || { cat "$WORK/dropbear.log"; fail "the ssh server does not answer"; }
# left_in NAMESPACE: its processes but the ssh server and its sessions' own (all named dropbear).
left_in() {
  local pid
  for pid in $(ip netns pids "$1"); do
    [ "$(cat "/proc/$pid/comm" 2> /dev/null)" = dropbear ] || echo "$pid"
  done
}
# nothing_left_on WHEN NAMESPACE...: within 10 s (processes that were told to go, leaving).
nothing_left_on() {
  local when=$1 ns left
  shift
  for _ in $(seq 100); do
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
grep -q "discovery server 0 of DDS domain $ERC_DOMAIN listening on 10.252.0.3:" "$WORK/server.out" || fail "server 0 not on the ssh host"
cmp "$WORK/one/steps.csv" "$WORK/server/steps.csv" || fail "the run with the world on the ssh host differs from the single-host one"
left_on_ssh_host "after the run with the world and a discovery server there"
echo "the world and a discovery server on the ssh host: the same recording, nothing left there"
# interrupted HOSTS SIGNAL EXPECTED_RC: a paced run, the signal to the launcher once the world runs.
interrupted() {
  # Not through on_base: $! must be the launcher (ip netns exec becomes it), not a subshell.
  ip netns exec "${hosts[0]}" "$LAUNCH" "$SCEN/paper-pentagon.yaml" --hosts "$1" --domain "$ERC_DOMAIN" --pace 1 > "$WORK/out" 2>&1 &
  local launcher=$! rc=0 tmp
  wait_for_run_start
  # The launcher's temporary directory, where its children read the scenario.
  tmp=$(pgrep -af "erc-agent .* --domain $ERC_DOMAIN( |\$)" | grep -o "/tmp/erc-launch-[A-Za-z0-9]*" | head -1)
  [ -n "$tmp" ] || fail "no agent reads its scenario from the launcher's temporary directory"
  sleep 1
  kill "-$2" $launcher
  wait $launcher || rc=$?
  [ "$rc" -eq "$3" ] || { cat "$WORK/out"; fail "$(basename "$1"), SIG$2: the launcher exited with $rc, expected $3"; }
  left_on_ssh_host "after SIG$2 to the launcher ($(basename "$1"))"
  # A launcher that is interrupted removes it; one killed cannot, so the test does.
  if [ "$2" = KILL ]; then rm -rf "$tmp"; elif [ -e "$tmp" ]; then fail "SIG$2: the launcher left $tmp"; fi
}
interrupted "$WORK/ssh-hosts.yaml" INT 130
echo "Ctrl-C: nothing left on the ssh host"
interrupted "$WORK/ssh-world.yaml" INT 130
echo "Ctrl-C with the world on the ssh host: nothing left there"
for hosts_file in ssh-hosts ssh-world; do
  interrupted "$WORK/$hosts_file.yaml" KILL 137
  nothing_left_on "after kill -9 of the launcher ($hosts_file.yaml)" "${hosts[@]}"
done
echo "kill -9 of the launcher, with the world on base or on the ssh host: nothing left on any host"
echo PASS
