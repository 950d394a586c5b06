#!/usr/bin/env python3
"""Where a lockstep step's time goes, from a capture of its datagrams (tools/bench/lockstep_profile.sh).

Reads a pcap of one lockstep run on the loopback interface (DDS domain DOMAIN) and splits every step
by what is on the wire: the world sending its sensor samples, each robot's first peer state after
its sensors arrived, each robot's command after its last peer state, and the world's next step
after the last command. Prints the median and 90th percentile of each phase in microseconds.
Senders are known by the identity in their GUID prefix (bytes 8-11), receivers by the port.
Usage: lockstep_profile.py CAPTURE.pcap DOMAIN
"""
import statistics
import struct
import sys

import rtps_pcap

WORLD = 0x45524300  # common/participant_ids.cpp
ROBOT_TAG = 0x01000000
DATA = 0x15


def datagrams(path, domain):
    """(time s, sender: 'w' or robot id, receiver port slot, writer) of every user datagram with a DATA."""
    base = 7400 + 250 * domain
    for t, port, payload in rtps_pcap.datagrams(path):
        if (port - base - 11) % 2 != 0:
            continue  # discovery (metatraffic)
        identity = struct.unpack("<I", payload[16:20])[0]
        # The writer of the first DATA: after extraFlags, octetsToInlineQos and readerId.
        writer = next((body[8:12] for kind, body in rtps_pcap.submessages(payload) if kind == DATA), None)
        if writer is None:
            continue
        if identity == WORLD:
            sender = "w"
        elif identity & 0xFF000000 == ROBOT_TAG:
            sender = identity & 0x00FFFFFF
        else:
            continue  # a tool
        yield t, sender, (port - base - 11) // 2, (sender, writer)


def main():
    path, domain = sys.argv[1], int(sys.argv[2])
    phases = {k: [] for k in ("world sends its sensor samples", "sensors in -> robot's state out",
                              "last peer state in -> robot's command out", "last command in -> world's next step out",
                              "whole step")}
    # The world's sensor writers each send to one robot; its status writer sends to all of them.
    packets = list(datagrams(path, domain))  # the capture is read once
    receivers = {}
    for _, sender, slot, writer in packets:
        receivers.setdefault(writer, set()).add(slot)
    step = None  # the step being read: its times
    for t, sender, slot, writer in packets:
        if sender == "w" and len(receivers[writer]) > 1:
            continue  # the world's status
        if sender == "w" and slot > 0:
            if step is None or step["commands"]:  # a new step: the previous one is complete
                if step:
                    finish(step, t, phases)
                step = {"start": t, "last_world": t, "sensors": {}, "state_out": {}, "last_peer_in": {}, "commands": {}}
            step["last_world"] = t
            step["sensors"].setdefault(slot, t)
        elif step is not None and sender != "w" and slot > 0:  # a peer state
            step["state_out"].setdefault(sender, t)
            step["last_peer_in"][slot] = t
        elif step is not None and sender != "w" and slot == 0:  # a command
            step["commands"].setdefault(sender, t)
    def row(name, values):
        if not values:
            print(f"{name:<44} (none)")
            return
        values = sorted(v * 1e6 for v in values)
        p90 = values[int(0.9 * (len(values) - 1))]
        print(f"{name:<44}{statistics.median(values):>9.0f}{p90:>9.0f}{len(values):>8}")
    print(f"{'phase (microseconds)':<44}{'median':>9}{'p90':>9}{'count':>8}")
    for name, values in phases.items():
        row(name, values)


def finish(step, next_start, phases):
    phases["world sends its sensor samples"].append(step["last_world"] - step["start"])
    # Robot slots are 1..n in robot order; a robot's own id is its sender id. Match by order.
    slots = sorted(step["sensors"])
    robots = sorted(step["state_out"])
    for slot, robot in zip(slots, robots):
        phases["sensors in -> robot's state out"].append(step["state_out"][robot] - step["sensors"][slot])
        if robot in step["commands"] and slot in step["last_peer_in"]:
            phases["last peer state in -> robot's command out"].append(step["commands"][robot] - step["last_peer_in"][slot])
    phases["last command in -> world's next step out"].append(next_start - max(step["commands"].values()))
    phases["whole step"].append(next_start - step["start"])


if __name__ == "__main__":
    main()
