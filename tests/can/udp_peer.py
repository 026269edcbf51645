#!/usr/bin/env python3
"""python-can's udp_multicast interface as a peer of slimo's UDP bus (Debian's python3-can).

  udp_peer.py listen GROUP PORT COUNT TIMEOUT   prints the frames received, one JSON list
  udp_peer.py send GROUP PORT FRAMES_JSON       sends [{"id":..,"data":"hex","ext":b,"rtr":b}]
A missing python-can is a failure, not a skip."""
import json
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


if __name__ == "__main__":
    {"listen": listen, "send": send}[sys.argv[1]](*sys.argv[2:])
