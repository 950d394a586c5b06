"""Reading RTPS datagrams and their submessages out of a pcap capture (the benchmarks' captures)."""
import struct


def datagrams(path):
    """(time s, destination UDP port, UDP payload) of every RTPS datagram of the capture."""
    with open(path, "rb") as f:
        header = f.read(24)
        offset = {1: 14, 113: 16, 0: 4}.get(struct.unpack("<I", header[20:24])[0], 14)  # link header
        while True:
            record = f.read(16)
            if len(record) < 16:
                return
            sec, usec, length, _ = struct.unpack("<IIII", record)
            packet = f.read(length)
            ip = packet[offset:]
            udp = ip[(ip[0] & 15) * 4:]
            payload = udp[8:]
            if payload[:4] == b"RTPS":
                yield sec + usec / 1e6, struct.unpack(">H", udp[2:4])[0], payload


def submessages(payload):
    """(kind, body) of each submessage of an RTPS datagram, as far as the capture holds it."""
    i = 20  # after the RTPS header
    while i + 4 <= len(payload):
        kind, flags = payload[i], payload[i + 1]
        size = struct.unpack("<H" if flags & 1 else ">H", payload[i + 2:i + 4])[0]
        yield kind, payload[i + 4:i + 4 + size]
        if size == 0:
            return  # the last submessage runs to the end of the datagram
        i += 4 + size
