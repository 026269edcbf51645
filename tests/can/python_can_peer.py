#!/usr/bin/python3
"""python-can (Debian's python3-can) on the other side of slimo's candump logs:

  python_can_peer.py read LOG          prints, as JSON, the messages CanutilsLogReader reads
  python_can_peer.py write JSON LOG    writes the messages listed in JSON with CanutilsLogWriter

A message is {"time_us", "channel", "id", "extended", "remote", "error", "dlc", "data" (hex),
"rx"}. Times cross as integer microseconds: python-can holds them as float seconds, which
are exact to well under a microsecond for Unix times, so rounding recovers them exactly."""
import json
import sys
from decimal import Decimal

from can import Message
from can.io.canutils import CanutilsLogReader, CanutilsLogWriter


def micros(seconds):
    return int((Decimal(seconds) * 1_000_000).to_integral_value())


def as_json(msg):
    return {
        "time_us": micros(msg.timestamp),
        "channel": msg.channel,
        "id": msg.arbitration_id,
        "extended": msg.is_extended_id,
        "remote": msg.is_remote_frame,
        "error": msg.is_error_frame,
        "dlc": msg.dlc,
        "data": bytes(msg.data).hex().upper(),
        "rx": msg.is_rx,
    }


def as_message(m):
    return Message(
        timestamp=m["time_us"] / 1_000_000,
        channel=m["channel"],
        arbitration_id=m["id"],
        is_extended_id=m["extended"],
        is_remote_frame=m["remote"],
        is_error_frame=m["error"],
        dlc=m["dlc"],
        data=bytes.fromhex(m["data"]),
        is_rx=m["rx"],
        check=True,
    )


def main(argv):
    if len(argv) == 3 and argv[1] == "read":
        json.dump([as_json(msg) for msg in CanutilsLogReader(argv[2])], sys.stdout)
    elif len(argv) == 4 and argv[1] == "write":
        with open(argv[2]) as f:
            messages = json.load(f)
        with CanutilsLogWriter(argv[3]) as writer:
            for m in messages:
                writer.on_message_received(as_message(m))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
