#!/usr/bin/env python3
"""python-can's slcan interface as a peer of slimo's SLCAN bus (Debian's python3-can and
python3-serial), on a serial device such as the slave side of a pty.

  slcan_peer.py listen DEVICE COUNT TIMEOUT   prints "ready", then the frames received as one
                                              JSON list [{"id","data","ext","rtr","dlc"}]
  slcan_peer.py send DEVICE FRAMES_JSON       sends [{"id":..,"data":"hex","ext":b,"rtr":b}]
The bus is opened with bitrate=1000000, so python-can sends C, S8 and O first (and C at the
end). A missing python-can or pyserial is a failure, not a skip."""
import json
import sys
import time

try:
    import can
    import serial  # noqa: F401 (python-can's slcan needs it; without it can.Bus fails later)
except ImportError as e:
    sys.exit(f"python-can or pyserial is not installed ({e}); run toolchain/setup.sh")


def bus(device):
    return can.Bus(interface="slcan", channel=device, bitrate=1000000, sleep_after_open=0)


def listen(device, count, timeout):
    b = bus(device)
    print("ready", flush=True)
    got, end = [], time.time() + float(timeout)
    while len(got) < int(count) and time.time() < end:
        m = b.recv(0.1)
        if m is not None:
            got.append({"id": m.arbitration_id, "data": bytes(m.data).hex().upper(),
                        "ext": m.is_extended_id, "rtr": m.is_remote_frame, "dlc": m.dlc})
    b.shutdown()
    print(json.dumps(got), flush=True)


def send(device, frames):
    b = bus(device)
    for f in json.loads(frames):
        b.send(can.Message(arbitration_id=f["id"], data=bytes.fromhex(f["data"]),
                           is_extended_id=f["ext"], is_remote_frame=f["rtr"],
                           dlc=f.get("dlc")))
    b.shutdown()
    print("sent", flush=True)


if __name__ == "__main__":
    {"listen": listen, "send": send}[sys.argv[1]](*sys.argv[2:])
