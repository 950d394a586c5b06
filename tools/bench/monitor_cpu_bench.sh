#!/usr/bin/env bash
# Benchmark (not a test): erc-monitor's CPU while N simulated robots publish at R Hz, for the
# dashboard (in a tmux terminal of 120x40), for --json, and for --json with the live view for
# Foxglove (--foxglove) without a client and with one that subscribes to every channel and reads
# everything. Usage:
#   tools/bench/monitor_cpu_bench.sh [ROBOTS] [RATE_HZ] [SECONDS]      (build first)
source "$(dirname "$0")/lib.sh"
robots=${1:-20} rate=${2:-20} secs=${3:-20}
domain=${ERC_DOMAIN:-91}
work_dir 'tmux kill-server 2> /dev/null || true'
export TMUX_TMPDIR=$work
ticks=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

measure() {  # label pid
  sleep 3  # discovery and warm-up
  local a b
  a=$(cpu_ticks "$2")
  sleep "$secs"
  b=$(cpu_ticks "$2")
  "$py" -c "import sys; print('%-22s %6.2f %% of one core over %s s' % (sys.argv[1], 100.0 * (int(sys.argv[3]) - int(sys.argv[2])) / int(sys.argv[4]) / float(sys.argv[5]), sys.argv[5]))" \
    "$1" "$a" "$b" "$ticks" "$secs"
}

echo "$robots robots publishing at $rate Hz ($((robots * rate)) states/s), $(nproc) cores"
"$build/bin/erc-fake-swarm" --domain "$domain" --robots "$robots" --rate "$rate" --duration $((4 * secs + 25)) &
swarm=$!
tmux new-session -d -s bench -x 120 -y 40 "$build/bin/erc-monitor --domain $domain --accept-any-sender"
sleep 0.5
mon=$(pgrep -x erc-monitor | head -1)
measure "dashboard (tmux)" "$mon"
tmux capture-pane -p -t bench | head -3
tmux kill-session -t bench
"$build/bin/erc-monitor" --domain "$domain" --accept-any-sender --json --interval 0.2 > /dev/null &
mon=$!
measure "--json every 0.2 s" "$mon"
kill $mon 2> /dev/null || true
port=$((18000 + domain))
"$build/bin/erc-monitor" --domain "$domain" --accept-any-sender --json --interval 0.2 --foxglove "$port" > /dev/null 2> "$work/fox.err" &
mon=$!
measure "--json, --foxglove, no client" "$mon"
# A client of the protocol's bytes: the handshake, every advertised channel subscribed, then it
# reads and counts the messages.
"$py" - "$port" "$((secs + 5))" > "$work/client.out" <<'PYEOF' &
import json, socket, struct, sys, time
port, secs = int(sys.argv[1]), float(sys.argv[2])
s = socket.create_connection(("127.0.0.1", port))
s.sendall(b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
          b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
          b"Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n")
buf = b""
while b"\r\n\r\n" not in buf: buf += s.recv(65536)
buf = buf.split(b"\r\n\r\n", 1)[1]
def frames():
    global buf
    while True:
        while len(buf) < 2 or len(buf) < 2 + {126: 2, 127: 8}.get(buf[1] & 0x7F, 0): buf += s.recv(1 << 20)
        n, at = buf[1] & 0x7F, 2
        if n == 126: n, at = struct.unpack(">H", buf[2:4])[0], 4
        elif n == 127: n, at = struct.unpack(">Q", buf[2:10])[0], 10
        while len(buf) < at + n: buf += s.recv(1 << 20)
        yield buf[0] & 0x0F, buf[at:at + n]
        buf = buf[at + n:]
count, end, subscribed = 0, time.time() + secs, False
for op, payload in frames():
    if op == 1 and not subscribed:
        m = json.loads(payload)
        if m.get("op") == "advertise":
            req = json.dumps({"op": "subscribe", "subscriptions": [{"id": c["id"], "channelId": c["id"]} for c in m["channels"]]}).encode()
            s.sendall(bytes([0x81, 0x80 | 126]) + struct.pack(">H", len(req)) + b"\0\0\0\0" + req)
            subscribed = True
    elif op == 2:
        count += 1
    if time.time() > end: break
print(count)
PYEOF
client=$!
measure "--json, --foxglove, one client" "$mon"
wait "$client" 2> /dev/null || true
echo "the client received $(cat "$work/client.out") messages"
kill $mon $swarm 2> /dev/null || true
wait 2> /dev/null || true
grep -h "foxglove:" "$work/fox.err" || true
