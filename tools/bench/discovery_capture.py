#!/usr/bin/env python3
"""What a swarm's start-up sends, from a capture of its datagrams (tools/bench/discovery_capture.sh).

Counts the RTPS submessages of a capture by kind (DATA, HEARTBEAT, ACKNACK, GAP), by the endpoint
they belong to (the writer's entity id: the standard built-in endpoints by name, the programs'
own as "user"), by the sender's role (the identity in its GUID prefix: world, robot, tool or
discovery server) and by the receiving port (metatraffic or user data). Prints the rows with the
most submessages, per second of capture.
Usage: discovery_capture.py CAPTURE.pcap DOMAIN [ROWS]
"""
import collections
import struct
import sys

import rtps_pcap

# Entity ids of the built-in writers (RTPS 2.2, 9.3.1.3); a reader's ACKNACK names the writer too.
BUILTIN = {0x000100C2: "participant (PDP)", 0x000003C2: "publications (EDP)", 0x000004C2: "subscriptions (EDP)",
           0x000200C2: "liveliness (WLP)", 0x00010082: "participant (secure)", 0x000201C2: "participant message (secure)"}
KINDS = {0x15: "DATA", 0x16: "DATA_FRAG", 0x07: "HEARTBEAT", 0x06: "ACKNACK", 0x08: "GAP", 0x13: "NACK_FRAG"}
ROLES = {0x45524300: "world", 0x02000000: "tool"}  # common/participant_ids.cpp


def role(prefix):
    if prefix[2:7] == b"ERCDS":
        return "server"
    identity = struct.unpack("<I", prefix[8:12])[0]
    if identity in ROLES:
        return ROLES[identity]
    return "robot" if identity & 0xFF000000 == 0x01000000 else "other"


def main():
    path, domain = sys.argv[1], int(sys.argv[2])
    rows = int(sys.argv[3]) if len(sys.argv) > 3 else 15
    base = 7400 + 250 * domain
    counts, datagrams, first, last = collections.Counter(), 0, None, None
    for t, port, payload in rtps_pcap.datagrams(path):
        first, last, datagrams = first if first is not None else t, t, datagrams + 1
        to = "user data" if (port - base - 11) % 2 == 0 else "metatraffic"
        sender = role(payload[8:20])
        for kind, body in rtps_pcap.submessages(payload):
            at = 8 if kind in (0x15, 0x16) else 4  # DATA: extraFlags, octetsToInlineQos, readerId
            if kind in KINDS and len(body) >= at + 4:
                writer = struct.unpack(">I", body[at:at + 4])[0]
                counts[(KINDS[kind], BUILTIN.get(writer, "user"), sender, to)] += 1
    seconds = max((last or 0) - (first or 0), 1e-9)
    print(f"{datagrams} datagrams in {seconds:.2f} s ({datagrams / seconds:.0f} a second)")
    print(f"{'submessage':<10} {'endpoint':<22} {'from':<7} {'to':<12} {'per second':>10}")
    for (kind, endpoint, sender, to), n in counts.most_common(rows):
        print(f"{kind:<10} {endpoint:<22} {sender:<7} {to:<12} {n / seconds:>10.0f}")


if __name__ == "__main__":
    main()
