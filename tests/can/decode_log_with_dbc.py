#!/usr/bin/env python3
"""Decodes a candump log recorded by slimo with slimo's DBC, using only other people's tools:
python-can's CanutilsLogReader reads the log, canmatrix decodes each frame through the DBC.

  decode_log_with_dbc.py slimo.dbc bench.log [--print N]

Exits 1 when a frame is not in the DBC or the SIL samples' sequence does not count up."""
import sys

try:
    import can
    import canmatrix.formats
    from canmatrix import ArbitrationId
except ImportError as e:
    sys.exit(f"python-can or canmatrix is missing ({e}); run toolchain/setup.sh")


def main():
    db = canmatrix.formats.loadp_flat(sys.argv[1])
    show = int(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[3] == "--print" else 0
    frames, unknown, last_sequence, bad_sequence = 0, 0, 0, 0
    for message in can.CanutilsLogReader(sys.argv[2]):
        frame = db.frame_by_id(ArbitrationId(message.arbitration_id))
        if frame is None:
            unknown += 1
            continue
        signals = {name: s.phys_value for name, s in frame.decode(message.data).items()}
        if frame.name == "SilSample":
            bad_sequence += int(signals["sequence"]) != last_sequence + 1
            last_sequence = int(signals["sequence"])
        if frames < show:
            values = ", ".join(f"{k}={v}" for k, v in signals.items())
            print(f"{message.timestamp:10.6f}  {frame.name:20s} {values}")
        frames += 1
    print(f"{frames} frames decoded, {unknown} unknown, {last_sequence} samples, "
          f"{bad_sequence} out of sequence")
    sys.exit(1 if unknown or bad_sequence or frames == 0 else 0)


if __name__ == "__main__":
    main()
