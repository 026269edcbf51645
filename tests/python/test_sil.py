"""slimo.sil() returns what `slimo sil --json` prints and the trace `--trace` writes."""

import json

import numpy as np
import pytest

import slimo
from conftest import expect_refused_as_cli

# The keys that measure the machine, not the run.
TIMING_KEYS = {"wall_seconds", "real_time_factor", "run_id"}


def comparable(result):
    return {k: v for k, v in result.items() if k not in TIMING_KEYS and "wall" not in k}


def cli_run(cli, tmp_path, *args):
    trace = tmp_path / "trace.csv"
    status, out, err = cli("sil", "--json", "--trace", str(trace), *args)
    assert status in (0, 3), err
    return json.loads(out), np.genfromtxt(trace, delimiter=",", names=True), status


def assert_trace_equals_csv(trace, csv):
    assert list(trace) == list(csv.dtype.names)
    for name, column in trace.items():
        assert len(column) == len(csv[name]), name
        np.testing.assert_allclose(column, csv[name], rtol=5e-9, atol=0, err_msg=name)


@pytest.mark.parametrize("args, options", [
    ((), {}),
    (("--plant", "two-mass", "--duration", "0.4", "--units", "si"),
     {"plant": "two-mass", "duration": 0.4, "units": "si"}),
    (("--duration", "0.3", "--mode", "continuous-real", "--step", "10"),
     {"duration": 0.3, "mode": "continuous-real", "step": 10}),
])
def test_run_equals_the_cli(cli, tmp_path, args, options):
    result, csv, status = cli_run(cli, tmp_path, *args)
    run = slimo.sil(**options)
    assert run.status == status
    assert comparable(run.result) == comparable(result)
    assert_trace_equals_csv(run.trace, csv)


def test_trace_rate_thins_the_trace():
    full = slimo.sil(duration=0.2)
    thin = slimo.sil(duration=0.2, trace_rate=1000)
    assert len(thin.trace["t"]) == 201
    assert len(full.trace["t"]) > len(thin.trace["t"])
    assert slimo.sil(duration=0.2, trace=False).trace is None


def test_bad_mode_raises_the_cli_message(cli):
    expect_refused_as_cli(cli, slimo.sil, ["sil", "--mode", "warp"], mode="warp")


def test_a_required_settling_is_the_exit_status():
    short = slimo.sil(duration=0.05, trace=False, require_settled=True)
    assert short["outcome"] == "not_settled"
    assert short.status == 4
    assert slimo.sil(duration=0.05, trace=False).status == 0
