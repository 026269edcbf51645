"""read_candump decodes a `slimo sil --candump` log as `slimo decode` does."""

import json

import numpy as np
import pytest

import slimo


def test_sil_log_decodes_like_slimo_decode(cli, tmp_path):
    log = tmp_path / "run.log"
    status, _, err = cli("sil", "--duration", "0.1", "--candump", str(log))
    assert status == 0, err
    messages = slimo.read_candump(log)
    status, out, err = cli("decode", str(log), "--json")
    assert status == 0, err
    decoded = json.loads(out)
    assert messages, "no message decoded"
    counts = {}
    for frame in decoded["frames"]:
        counts[frame["message"]] = counts.get(frame["message"], 0) + 1
    assert {name: len(m["time_s"]) for name, m in messages.items()} == counts
    first = decoded["frames"][0]
    ours = messages[first["message"]]
    assert ours["time_s"][0] == first["time_s"]
    for signal, decoded_signal in first["signals"].items():
        assert ours[signal][0] == pytest.approx(decoded_signal["value"], rel=1e-12), signal
    for name, columns in messages.items():
        assert np.all(np.diff(columns["time_s"]) >= 0), name
        assert all(len(v) == len(columns["time_s"]) for v in columns.values()), name


def test_missing_log_raises_value_error(tmp_path):
    with pytest.raises(ValueError):
        slimo.read_candump(tmp_path / "none.log")
