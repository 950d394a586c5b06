#!/usr/bin/env python3
"""Where a lockstep step's time goes, from a capture of its datagrams (tools/bench/lockstep_profile.sh).

Reads a pcap of one lockstep run on the loopback interface (DDS domain DOMAIN) and splits every step
by what is on the wire: the world sending its sensor samples, each robot's first peer state after
its sensors arrived, each robot's command after its last peer state, and the world's next step
after the last command. Prints the median and 90th percentile of each phase in microseconds.
Senders are known by the identity in their GUID prefix (bytes 8-11), receivers by the port.
With --chain (the sequential update, where a step is a chain through every robot in decision
order), each link of the chain instead: the world's sensors to the first robot, each robot from its
last input in to its first datagram out and from there to its datagram to the next robot, the last
robot's command, and the world's next step.
Usage: lockstep_profile.py CAPTURE.pcap DOMAIN [--chain]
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
    if "--chain" in sys.argv[3:]:
        chain(path, domain)
        return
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
    print_phases(phases)


def print_phases(phases, width=44):
    print(f"{'phase (microseconds)':<{width}}{'median':>9}{'p90':>9}{'count':>8}")
    for name, values in phases.items():
        if not values:
            print(f"{name:<{width}} (none)")
            continue
        values = sorted(v * 1e6 for v in values)
        p90 = values[int(0.9 * (len(values) - 1))]
        print(f"{name:<{width}}{statistics.median(values):>9.0f}{p90:>9.0f}{len(values):>8}")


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


def chain(path, domain):
    """The sequential update's chain, link by link (see the module's text)."""
    packets = list(datagrams(path, domain))
    receivers = {}
    for _, sender, slot, writer in packets:
        receivers.setdefault(writer, set()).add(slot)
    # The world's sensors of a step may still go out after the first robots' commands: a step
    # ends with the command of every robot.
    swarm = {sender for _, sender, slot, _ in packets if sender != "w" and slot == 0}
    steps, step = [], None  # each step: its start and its robots' datagrams (time, sender, slot)
    for t, sender, slot, writer in packets:
        if sender == "w" and len(receivers[writer]) > 1:
            continue  # the world's status
        if sender == "w" and slot > 0:
            if step is None or set(step["commands"]) == swarm:
                step = {"start": t, "last_sensor": {}, "sent": [], "commands": {}}
                steps.append(step)
            step["last_sensor"][slot] = t
        elif step is not None and sender != "w":
            step["sent"].append((t, sender, slot))
            if slot == 0:
                step["commands"].setdefault(sender, t)
    phases = {}
    for this, after in zip(steps, steps[1:]):
        links = chain_links(this, after) if set(this["commands"]) == swarm else None
        for name, value in links or []:
            phases.setdefault(name, []).append(value)
    print_phases(phases, width=54)


def chain_links(this, after):
    """The links of one step's chain, or None when it is incomplete (the start, a loss)."""
    robots = sorted(this["commands"])  # decision order; robot k of that order has slot k + 1
    if len(robots) < 2:
        return None
    def first(after_t, sender, slot=None):
        return next((t for t, s, sl in this["sent"] if t >= after_t and s == sender and (slot is None or sl == slot)), None)
    if 1 not in this["last_sensor"]:
        return None
    ready = this["last_sensor"][1]
    links = [(f"world: first sensor sample -> robot {robots[0]}'s last", ready - this["start"])]
    for k, robot in enumerate(robots):
        out = first(ready, robot)
        if out is None:
            return None
        links.append((f"robot {robot}: last input in -> first datagram out", out - ready))
        if k + 1 == len(robots):
            command = first(ready, robot, 0)
            if command is None:
                return None
            links.append((f"robot {robot}: first datagram out -> its command", command - out))
            links.append(("world: last command in -> next step out", after["start"] - max(this["commands"].values())))
            links.append(("whole step", after["start"] - this["start"]))
            return links
        to_next = first(ready, robot, k + 2)
        if to_next is None:
            return None
        links.append((f"robot {robot}: first datagram out -> its one to robot {robots[k + 1]}", to_next - out))
        ready = max(to_next, this["last_sensor"].get(k + 2, to_next))
    return links

if __name__ == "__main__":
    main()
