#!/usr/bin/env python3
"""Decodes a candump log recorded by slimo with slimo's DBCs, using only other people's tools:
python-can's CanutilsLogReader reads the log, canmatrix decodes each frame through the DBCs.

  decode_log_with_dbc.py slimo.dbc [sil_bridge.dbc ...] bench.log [--print N] [--compare-csv CSV]

A SIL or PIL bus carries the host <-> drive protocol and the SIL bridge's: given slimo.dbc
alone, the sil_bridge.dbc beside it is read too. Exits 1 when a frame is in no DBC or the SIL
samples' sequence does not count up, and with --compare-csv when the table `slimo decode --csv`
wrote for the same log differs from what canmatrix decodes (a frame, a name, a value)."""
import argparse
import csv
import os
import sys

CSV_HEADER = ["time_s", "interface", "id", "message", "sender", "signal", "value", "unit"]


def arguments():
    """The DBC files, the log and the options."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     usage="%(prog)s DBC [DBC ...] LOG [--print N] "
                                           "[--compare-csv CSV]")
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="the DBC files, then the candump log")
    parser.add_argument("--print", type=int, default=0, metavar="N", dest="show",
                        help="print the first N decoded frames")
    parser.add_argument("--compare-csv", metavar="CSV",
                        help="compare with the table of `slimo decode LOG --csv`")
    args = parser.parse_args()
    if len(args.files) < 2:
        parser.error("give the DBC files and then the log")
    dbcs, log = args.files[:-1], args.files[-1]
    bridge = os.path.join(os.path.dirname(dbcs[0]), "sil_bridge.dbc")
    if len(dbcs) == 1 and os.path.basename(dbcs[0]) == "slimo.dbc" and os.path.exists(bridge):
        dbcs.append(bridge)
    return dbcs, log, args


def decoded_frames(dbc_files, log):
    """(timestamp, id, message name or None, {signal: value}) for every frame of the log."""
    try:  # after the arguments, so that --help works without the tools
        import can
        import canmatrix.formats
        from canmatrix import ArbitrationId
    except ImportError as e:
        sys.exit(f"python-can or canmatrix is missing ({e}); run toolchain/setup.sh")
    dbs = [canmatrix.formats.loadp_flat(f) for f in dbc_files]
    for message in can.CanutilsLogReader(log):
        frame = next((f for f in (db.frame_by_id(ArbitrationId(message.arbitration_id))
                                  for db in dbs) if f is not None), None)
        if frame is None:
            yield message.timestamp, message.arbitration_id, None, {}
            continue
        signals = {name: s.phys_value for name, s in frame.decode(message.data).items()}
        yield message.timestamp, message.arbitration_id, frame.name, signals


def csv_disagreements(frames, table):
    """What differs between canmatrix's frames and slimo's table: its rows, one per signal (one
    row with no signal for a frame that has none), in the log's order."""
    with open(table, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != CSV_HEADER:
        return [f"{table}: the header is {rows[:1]}, not {CSV_HEADER}"]
    rows, bad = rows[1:], []
    for time, identifier, name, signals in frames:
        for signal in signals or [""]:
            if not rows:
                return bad + [f"{table} ends before the frame at {time:.6f} s, id {identifier:X}"]
            row, rows = rows[0], rows[1:]
            if len(row) != len(CSV_HEADER):
                bad.append(f"{row}: {len(row)} fields")
                continue
            if abs(float(row[0]) - time) > 5e-7 or int(row[2], 16) != identifier:
                bad.append(f"{row}: canmatrix has the frame at {time:.6f} s, id {identifier:X}")
            elif row[3] != (name or "") or row[5] != signal:
                bad.append(f"{row}: canmatrix has {name}.{signal}")
            elif signal and abs(float(row[6]) - float(signals[signal])) > \
                    1e-9 * max(1.0, abs(float(signals[signal]))):
                bad.append(f"{row}: canmatrix decodes {signals[signal]}")
    return bad + [f"{table}: {len(rows)} rows more than the log's frames"] * (len(rows) > 0)


def main():
    dbc_files, log, args = arguments()
    frames = list(decoded_frames(dbc_files, log))
    decoded, unknown, last_sequence, bad_sequence = 0, 0, 0, 0
    for time, _, name, signals in frames:
        if name is None:
            unknown += 1
            continue
        if name == "SilSample":
            bad_sequence += int(signals["sequence"]) != last_sequence + 1
            last_sequence = int(signals["sequence"])
        if decoded < args.show:
            values = ", ".join(f"{k}={v}" for k, v in signals.items())
            print(f"{time:10.6f}  {name:20s} {values}")
        decoded += 1
    print(f"{decoded} frames decoded, {unknown} unknown, {last_sequence} samples, "
          f"{bad_sequence} out of sequence")
    bad = csv_disagreements(frames, args.compare_csv) if args.compare_csv else []
    for line in bad[:10]:
        print(line)
    if args.compare_csv:
        print(f"{args.compare_csv}: {len(bad)} disagreements with canmatrix")
    sys.exit(1 if unknown or bad_sequence or decoded == 0 or bad else 0)


if __name__ == "__main__":
    main()
