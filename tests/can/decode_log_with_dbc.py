#!/usr/bin/env python3
"""Decodes a candump log recorded by slimo with slimo's DBCs, using only other people's tools:
python-can's CanutilsLogReader reads the log, canmatrix decodes each frame through the DBCs.

  decode_log_with_dbc.py slimo.dbc [sil_bridge.dbc ...] bench.log [--print N]

A SIL or PIL bus carries the host <-> drive protocol and the SIL bridge's: given slimo.dbc
alone, the sil_bridge.dbc beside it is read too. Exits 1 when a frame is in no DBC or the SIL
samples' sequence does not count up."""
import os
import sys

try:
    import can
    import canmatrix.formats
    from canmatrix import ArbitrationId
except ImportError as e:
    sys.exit(f"python-can or canmatrix is missing ({e}); run toolchain/setup.sh")


def arguments(argv):
    """The DBC files, the log and the number of frames to print."""
    show = 0
    if len(argv) > 2 and argv[-2] == "--print":
        show, argv = int(argv[-1]), argv[:-2]
    if len(argv) < 2:
        sys.exit(__doc__)
    dbcs, log = argv[:-1], argv[-1]
    bridge = os.path.join(os.path.dirname(dbcs[0]), "sil_bridge.dbc")
    if len(dbcs) == 1 and os.path.basename(dbcs[0]) == "slimo.dbc" and os.path.exists(bridge):
        dbcs.append(bridge)
    return dbcs, log, show


def frame_of(dbs, arbitration_id):
    for db in dbs:
        frame = db.frame_by_id(ArbitrationId(arbitration_id))
        if frame is not None:
            return frame
    return None


def main():
    dbc_files, log, show = arguments(sys.argv[1:])
    dbs = [canmatrix.formats.loadp_flat(f) for f in dbc_files]
    frames, unknown, last_sequence, bad_sequence = 0, 0, 0, 0
    for message in can.CanutilsLogReader(log):
        frame = frame_of(dbs, message.arbitration_id)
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
