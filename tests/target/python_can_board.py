#!/usr/bin/env python3
"""python-can's slcan interface talking to the firmware in QEMU (Debian's python3-can and
python3-serial; pyserial's socket:// URL reaches QEMU's serial TCP server).

  python_can_board.py URL NODE   sends ParameterRead(index 0) and BoardStatusRequest to NODE,
                                 prints the answers as JSON {"parameter_value": [bytes],
                                 "board_status": [bytes]}, exit 1 when one does not come.
Ids are node * 32 + command (firmware/protocol/protocol.toml). A missing python-can or pyserial
is a failure, not a skip."""
import json
import sys
import time

try:
    import can
    import serial  # noqa: F401 (python-can's slcan needs it)
except ImportError as e:
    sys.exit(f"python-can or pyserial is not installed ({e}); run toolchain/setup.sh")

PARAMETER_READ, PARAMETER_VALUE, BOARD_STATUS_REQUEST, BOARD_STATUS = 8, 9, 19, 20


def main():
    url, node = sys.argv[1], int(sys.argv[2])
    bus = can.Bus(interface="slcan", channel=url, bitrate=1000000, sleep_after_open=0)
    bus.send(can.Message(arbitration_id=node * 32 + PARAMETER_READ, data=[0],
                         is_extended_id=False))
    bus.send(can.Message(arbitration_id=node * 32 + BOARD_STATUS_REQUEST, data=[],
                         is_extended_id=False))
    wanted = {node * 32 + PARAMETER_VALUE: "parameter_value",
              node * 32 + BOARD_STATUS: "board_status"}
    got, end = {}, time.time() + 10.0
    while len(got) < len(wanted) and time.time() < end:
        m = bus.recv(0.2)
        if m is not None and m.arbitration_id in wanted:
            got[wanted[m.arbitration_id]] = list(m.data)
    bus.shutdown()
    print(json.dumps(got))
    sys.exit(0 if len(got) == len(wanted) else 1)


if __name__ == "__main__":
    main()
