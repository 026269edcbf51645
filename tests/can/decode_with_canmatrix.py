#!/usr/bin/env python3
"""Decodes frames with canmatrix (Debian's python3-canmatrix) through slimo's DBC and compares
with the physical values slimo's own codec gave. Usage: decode_with_canmatrix.py DBC CASES.json
CASES.json: [{"id": 35, "data": "40787D01...", "values": {"position": 25.0, ...}}, ...]
Exit 0 when every value agrees to 1e-9 relative; a missing canmatrix is a failure."""
import json
import sys

try:
    import canmatrix.formats
    from canmatrix import ArbitrationId
except ImportError as e:  # the setup script installs python3-canmatrix
    sys.exit(f"canmatrix is not installed ({e}); run toolchain/setup.sh")


def main():
    db = canmatrix.formats.loadp_flat(sys.argv[1])
    cases = json.load(open(sys.argv[2]))
    bad = 0
    for case in cases:
        frame = db.frame_by_id(ArbitrationId(case["id"]))
        if frame is None:
            print(f"id {case['id']}: not in the DBC")
            bad += 1
            continue
        decoded = frame.decode(bytes.fromhex(case["data"]))
        for name, want in case["values"].items():
            got = float(decoded[name].phys_value)
            if abs(got - want) > 1e-9 * max(1.0, abs(want)):
                print(f"{frame.name}.{name}: canmatrix {got}, slimo {want}")
                bad += 1
    print(f"{len(cases)} frames, {bad} disagreements")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
