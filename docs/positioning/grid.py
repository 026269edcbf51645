#!/usr/bin/env python3
"""The README's positioning table: the bench of fig. 5.34 and its variations, run by a build's
slimo with a speed limit mode, each against its time-optimal bound.

    docs/positioning/grid.py BUILD_DIR MODE [DRAWS] [--speed SOURCE] [--require SHARE]
    # MODE: segments:6, braking-curve[:SHARE], ...; SOURCE: observer (the design's), ideal, ...

Each case is designed with the mode and its limits (slimo design --params-out), then run on the
simulated axis it names (--params with --set T_m=..., --torque): the inertia and the load are
the axis', not the design's. With a load the axis rests 0.2 s on it before the step, as a drive
holds its load before it moves; 1.5 per-unit of current needs a DAC of full scale 2. A mode a
design refuses falls back to one segment fewer (six segments for n_max = 0.3 are refused by
5.6.8). Prints one line a case: its ratio in_position_time_s / time_optimal_bound_s, the
overshoot in counts and the current-limit reversals, then how many miss the targets of issue 20
(ratio <= 1.10, overshoot <= 1 count, at most one reversal).

With DRAWS > 1 each case runs DRAWS times, its set point moved by (j + 1/2) / DRAWS of a count
(j = 0 .. DRAWS - 1) away from the count boundary: a landing's error is a fraction of a count and
its outcome all or nothing (in the band or not, past the far edge or not), so one run decides
little. A line a case then gives the share of its runs that meet the targets, the median and the
worst ratio, and the worst overshoot.

--speed runs every case with that fed-back speed (slimo sil --speed). --require SHARE exits 1
when fewer than that share of the runs (or, without DRAWS, of the cases) meet the targets: the
suite's guard of what the README states.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

T_M = 0.278  # the bench's inertia time constant (5.3)
T_THETA = 6.316e-3
COUNTS = 1440


def cases():
    out = [dict(step=s) for s in (1, 5, 25, 100, -25)]
    out += [dict(n_max=n) for n in (0.3, 0.9)] + [dict(i_max=i) for i in (0.5, 1.5)]
    out += [dict(tm=t) for t in (0.8, 1.2)] + [dict(load=m) for m in (0.3, -0.3)]
    out += [dict(step=s, tm=t, load=m) for s in (1, 100) for t in (0.8, 1.2) for m in (0.3, -0.3)]
    return out


DESIGNS = {}  # (mode, i_max, n_max) -> (parameter file, mode used), made before the runs


def design(slimo, scratch, mode, i_max, n_max):
    key = (mode, i_max, n_max)
    if key not in DESIGNS:
        path = os.path.join(scratch, f"set_{mode}_{i_max}_{n_max}.toml")
        done = subprocess.run([slimo, "design", "--i-max", str(i_max), "--n-max", str(n_max),
                               "--speed-limit", mode, "--params-out", path],
                              capture_output=True, text=True)
        if done.returncode == 0:
            DESIGNS[key] = (path, mode)
        elif mode.startswith("segments:") and int(mode[9:]) > 1:
            DESIGNS[key] = design(slimo, scratch, f"segments:{int(mode[9:]) - 1}", i_max, n_max)
        else:
            raise SystemExit(done.stderr)
    return DESIGNS[key]


def run(slimo, scratch, mode, step=25, i_max=1.0, n_max=0.6, tm=1.0, load=0.0, offset=0.0,
        speed=None):
    params, used = design(slimo, scratch, mode, i_max, n_max)
    start = 0.2 if load else 0.0
    name = f"run_{os.getpid()}_{step}_{i_max}_{n_max}_{tm}_{load}_{offset}.toml"
    scenario = os.path.join(scratch, name)
    step += (1.0 if step > 0 else -1.0) * offset / COUNTS
    with open(scenario, "w") as f:
        f.write(f"[run]\nduration = {start + 0.6 + abs(step) * T_THETA / n_max}\n")
        if i_max > 1.25:
            f.write("dac_full_scale = 2.0\n")
        f.write(f"\n[[setpoint]]\nt = {start}\nvalue = {step}\n")
    args = [slimo, "sil", "--json", "--scenario", scenario, "--params", params,
            "--set", f"T_m={T_M * tm}"]
    if speed:
        args += ["--speed", speed]
    if load:
        args += ["--torque", str(load * i_max)]
    done = subprocess.run(args, capture_output=True, text=True)
    if not done.stdout:
        raise SystemExit(f"{' '.join(args)}: exit {done.returncode}: {done.stderr.strip()}")
    j = json.loads(done.stdout)
    overshoot = (j["overshoot_pct"] or 0.0) / 100.0 * abs(step) * COUNTS
    return j["time_optimal_ratio"], overshoot, j["current_limit_reversals"], used


def meets(ratio, overshoot, reversals):
    return ratio is not None and ratio <= 1.10 and overshoot <= 1.0 and reversals <= 1


def print_single(results):
    met = 0
    for case, (ratio, overshoot, reversals, used) in zip(cases(), results):
        ok = meets(ratio, overshoot, reversals)
        met += ok
        shown = f"{ratio:.3f}" if ratio is not None else "not in position"
        print(f"{case} {used}: ratio {shown}, overshoot {overshoot:.2f} counts, "
              f"{reversals} reversals{'' if ok else '  (misses)'}")
    print(f"{len(results) - met} of {len(results)} cases miss the targets")
    return met


def print_draws(results, draws):
    met_all = 0
    for index, case in enumerate(cases()):
        runs = results[index * draws:(index + 1) * draws]
        met = sum(meets(*r[:3]) for r in runs)
        met_all += met
        ratios = sorted(r[0] if r[0] is not None else float("inf") for r in runs)
        worst_overshoot = max(r[1] for r in runs)
        print(f"{case} {runs[0][3]}: {met} of {draws} meet the targets, ratio median "
              f"{ratios[draws // 2]:.3f} worst {ratios[-1]:.3f}, overshoot worst "
              f"{worst_overshoot:.2f} counts")
    print(f"{met_all} of {len(results)} runs meet the targets")
    return met_all


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("mode")
    parser.add_argument("draws", nargs="?", type=int, default=1)
    parser.add_argument("--speed")
    parser.add_argument("--require", type=float)
    a = parser.parse_args()
    if a.draws < 1:
        parser.error("DRAWS must be at least 1")
    if a.require is not None and not 0.0 <= a.require <= 1.0:
        parser.error("SHARE must be within 0 to 1")
    return a


def main():
    a = arguments()
    slimo = os.path.join(a.build, "bin", "slimo")
    offsets = [(j + 0.5) / a.draws for j in range(a.draws)] if a.draws > 1 else [0.0]
    jobs = [dict(case, offset=o, speed=a.speed) for case in cases() for o in offsets]
    with tempfile.TemporaryDirectory() as scratch, ThreadPoolExecutor(2) as pool:
        for case in cases():  # each design once, before the runs that share it read it
            design(slimo, scratch, a.mode, case.get("i_max", 1.0), case.get("n_max", 0.6))
        results = list(pool.map(lambda c: run(slimo, scratch, a.mode, **c), jobs))
    met = print_single(results) if a.draws == 1 else print_draws(results, a.draws)
    if a.require is not None and met < a.require * len(results):
        print(f"fewer than {a.require:.0%} meet the targets", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
