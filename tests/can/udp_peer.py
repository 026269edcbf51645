#!/usr/bin/env python3
"""python-can's udp_multicast interface as a peer of slimo's UDP bus (Debian's python3-can).

  udp_peer.py listen GROUP PORT COUNT TIMEOUT   prints the frames received, one JSON list
  udp_peer.py send GROUP PORT FRAMES_JSON       sends [{"id":..,"data":"hex","ext":b,"rtr":b}]
  udp_peer.py junk GROUP PORT SECONDS ITEM...   prints "ready", then sends the items' datagrams
                                                in turn, one every 2 ms, for SECONDS, and prints
                                                how many it sent; an ITEM is hex:BYTES (raw) or
                                                a JSON object of keys changed in python-can's
                                                own datagram of 0x123#0102 ({"dlc": 255})
A missing python-can is a failure, not a skip."""
import json
import socket
import sys
import time

try:
    import can
except ImportError as e:
    sys.exit(f"python-can is not installed ({e}); run toolchain/setup.sh")


def bus(group, port):
    return can.Bus(interface="udp_multicast", channel=group, port=int(port))


def listen(group, port, count, timeout):
    b = bus(group, port)
    print("ready", flush=True)
    got, end = [], time.time() + float(timeout)
    while len(got) < int(count) and time.time() < end:
        m = b.recv(0.1)
        if m is not None:
            got.append({"id": m.arbitration_id, "data": m.data.hex().upper(),
                        "ext": m.is_extended_id, "rtr": m.is_remote_frame, "dlc": m.dlc})
    b.shutdown()
    print(json.dumps(got))


def send(group, port, frames):
    b = bus(group, port)
    time.sleep(0.2)
    for f in json.loads(frames):
        b.send(can.Message(arbitration_id=f["id"], data=bytes.fromhex(f["data"]),
                           is_extended_id=f["ext"], is_remote_frame=f["rtr"],
                           dlc=f.get("dlc")))
        time.sleep(0.01)
    b.shutdown()


def datagram(item):
    if item.startswith("hex:"):
        return bytes.fromhex(item[4:])
    from can.interfaces.udp_multicast.utils import msgpack, pack_message
    fields = msgpack.unpackb(pack_message(can.Message(arbitration_id=0x123, data=b"\x01\x02",
                                                      is_extended_id=False)))
    fields.update(json.loads(item))
    return msgpack.packb(fields, use_bin_type=True)


def junk(group, port, seconds, *items):
    datagrams = [datagram(item) for item in items]
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
    print("ready", flush=True)
    end, k = time.time() + float(seconds), 0
    while time.time() < end:
        s.sendto(datagrams[k % len(datagrams)], (group, int(port)))
        k += 1
        time.sleep(0.002)
    print(k, flush=True)


if __name__ == "__main__":
    {"listen": listen, "send": send, "junk": junk}[sys.argv[1]](*sys.argv[2:])
