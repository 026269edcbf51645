#!/usr/bin/env python3
"""The lowest sampling rate of the digital current loop at which a scenario (the bench of
fig. 5.34 by default) keeps the thesis' tolerances against the analog loop, run by a build's
slimo.

    docs/digital_current_loop/lowest_rate.py BUILD_DIR [--scenario FILE] [--from HZ] [--to HZ]
        [--step HZ] [--phases N] [--table HZ,HZ,...] [--expect HZ] [-- SLIMO_FLAGS...]

The analog run is `slimo sil --scenario FILE` (hybrid-real's comparator); the digital runs are
one `slimo campaign --current-loop digital:FS` over the rates FROM, FROM + STEP, .. TO, each at
N sampling phases (where within its period the loop samples at t = 0: the ADC's interrupt is
asynchronous to T_E, and a rate's figures move with it). A rate keeps the tolerances when, at
every phase, the run settles and is in position, and against the analog run

  - rise time, settling time and t_hg are within 10 % (the chapter-5 suite's tolerance on times),
  - the overshoot is within 0.5 percentage point and below 0.5 % (fig. 5.34: none),
  - the current-limit reversals are no more than the analog run's,
  - the peak current is within 10 % (the current limit i_max plus the band Delta_sh / k_i of
    the analog loop: what the drive's over-current trip must leave room for).

Prints a line a rate (its worst figures over the phases), then the lowest rate from which every
rate up to TO keeps the tolerances (none: exit 1). --table prints the README's comparison rows
(markdown) for those rates at the first phase; --expect exits 1 unless the lowest rate is HZ.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

TIME_TOLERANCE = 0.10
OVERSHOOT_POINTS = 0.5
PEAK_TOLERANCE = 0.10
TIMES = ("rise_time_s", "settling_time_s", "t_hg_s")


def slimo_json(slimo, args):
    done = subprocess.run([slimo] + args + ["--json"], capture_output=True, text=True)
    if not done.stdout:
        raise SystemExit(f"slimo {' '.join(args)}: exit {done.returncode}: {done.stderr.strip()}")
    return json.loads(done.stdout)


def campaign(slimo, base, a, scratch):
    table = os.path.join(scratch, "rates.csv")
    phases = f"0:{(a.phases - 1) / a.phases}:{1 / a.phases}" if a.phases > 1 else "0:0:1"
    args = [slimo, "campaign"] + base + [
        "--current-loop", f"digital:{a.start}", "--vary", f"current_rate={a.start}:{a.to}:{a.step}",
        "--vary", f"current_phase={phases}", "--out", table]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: exit {done.returncode}: {done.stderr.strip()}")
    rows = {}
    with open(table, newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(float(row["current_rate"]), []).append(row)
    return rows


def number(row, key):
    return float(row[key]) if row[key] not in ("", None) else None


def misses(row, analog):
    """The tolerances one digital run misses (empty: it keeps them all)."""
    out = []
    if row["outcome"] != "settled" or number(row, "in_position_time_s") is None:
        out.append(row["outcome"] if row["outcome"] != "settled" else "not in position")
        return out
    for key in TIMES:
        if abs(number(row, key) - analog[key]) > TIME_TOLERANCE * analog[key]:
            out.append(key)
    overshoot = number(row, "overshoot_pct") or 0.0
    if abs(overshoot - (analog["overshoot_pct"] or 0.0)) > OVERSHOOT_POINTS or overshoot >= 0.5:
        out.append("overshoot")
    if number(row, "current_limit_reversals") > analog["current_limit_reversals"]:
        out.append("reversals")
    if number(row, "peak_current") > (1.0 + PEAK_TOLERANCE) * analog["peak_current"]:
        out.append("peak_current")
    return out


def worst(rows, key):
    values = [number(r, key) for r in rows]
    return max(v for v in values if v is not None) if any(v is not None for v in values) else None


def table_row(name, j):
    def ms(key):
        return f"{j[key] * 1e3:.2f}" if j.get(key) is not None else "—"
    return (f"| {name} | {j['current_ripple']:.3f} | {j['max_switching_hz']:.0f} | {ms('t_hg_s')} "
            f"| {ms('rise_time_s')} | {j['overshoot_pct']:.2f} | {ms('settling_time_s')} "
            f"| {ms('in_position_time_s')} | {j['peak_current']:.3f} |")


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "..", "scenarios", "fig-5-34-bench-six-segments.toml")
    parser.add_argument("build")
    parser.add_argument("--scenario", default=os.path.normpath(default))
    parser.add_argument("--from", dest="start", type=int, default=2000)
    parser.add_argument("--to", type=int, default=60000)
    parser.add_argument("--step", type=int, default=1000)
    parser.add_argument("--phases", type=int, default=8)
    parser.add_argument("--table", default="")
    parser.add_argument("--expect", type=int)
    parser.add_argument("flags", nargs="*", help="more slimo sil flags (after --)")
    a = parser.parse_args()
    if a.phases < 1 or a.step <= 0 or a.to < a.start:
        parser.error("give --phases >= 1, --step > 0 and --to >= --from")
    return a


def main():
    a = arguments()
    slimo = os.path.join(a.build, "bin", "slimo")
    base = ["--scenario", a.scenario] + a.flags
    analog = slimo_json(slimo, ["sil"] + base)
    with tempfile.TemporaryDirectory() as scratch:
        rows = campaign(slimo, base, a, scratch)
    keeps = {}
    for rate in sorted(rows):
        missed = sorted({m for r in rows[rate] for m in misses(r, analog)})
        keeps[rate] = not missed
        print(f"{rate:8.0f} Hz: peak current {worst(rows[rate], 'peak_current'):.3f}, ripple "
              f"{worst(rows[rate], 'current_ripple'):.3f}, max switching "
              f"{worst(rows[rate], 'max_switching_hz'):.0f} Hz"
              + (f"  (misses {', '.join(missed)})" if missed else ""))
    lowest = None
    for rate in sorted(rows, reverse=True):
        if not keeps[rate]:
            break
        lowest = rate
    print(f"analog: peak current {analog['peak_current']:.3f}, ripple "
          f"{analog['current_ripple']:.3f}, max switching {analog['max_switching_hz']:.0f} Hz")
    print(f"lowest rate keeping the tolerances: "
          f"{f'{lowest:.0f} Hz' if lowest is not None else f'none up to {a.to} Hz'}")
    if a.table:
        print("| current loop | ripple (pu, p-p at rest) | max switching (Hz) | t_hg (ms) "
              "| rise (ms) | overshoot (%) | settling (ms) | in position (ms) | peak current (pu) |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        print(table_row("analog (hybrid-real)", analog))
        for rate in a.table.split(","):
            j = slimo_json(slimo, ["sil"] + base + ["--current-loop", f"digital:{rate}"])
            print(table_row(f"digital:{rate}", j))
    if lowest is None or (a.expect is not None and lowest != a.expect):
        sys.exit(1)


if __name__ == "__main__":
    main()
