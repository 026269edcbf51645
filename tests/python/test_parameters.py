"""Parameter files read and written from Python are the files the CLI reads and writes."""

import pytest

import slimo


def test_round_trip_keeps_the_file(cli, tmp_path):
    written = tmp_path / "cli.toml"
    status, _, err = cli("design", "--plant", "two-mass", "--params-out", str(written))
    assert status == 0, err
    copy = tmp_path / "copy.toml"
    slimo.write_parameter_file(copy, slimo.read_parameter_file(written))
    assert copy.read_text() == written.read_text()


def test_design_writes_the_set_and_gains_change(tmp_path):
    path = tmp_path / "set.toml"
    slimo.design(params_out=str(path))
    p = slimo.read_parameter_file(path)
    assert p.structure == "position-integrator" and p.plant == "rigid" and p.te == 0.0025
    assert "K_n" in p.gains
    p.gains = {"K_n": 40.0}
    slimo.write_parameter_file(path, p)
    assert slimo.read_parameter_file(path).gains["K_n"] == 40.0
    # The firmware checks the set as the CLI does: the speed limiter follows the speed gains.
    with pytest.raises(ValueError, match="set k_mn = 40"):
        slimo.sil(params=str(path), duration=0.2)
    p.k_mn = 40.0
    slimo.write_parameter_file(path, p)
    assert slimo.sil(params=str(path), duration=0.2)["outcome"] in ("settled", "not_settled")


def test_unknown_gain_and_bad_file_raise_value_error(tmp_path):
    path = tmp_path / "set.toml"
    slimo.design(params_out=str(path))
    p = slimo.read_parameter_file(path)
    with pytest.raises(ValueError, match="K_x is not a gain"):
        p.gains = {"K_x": 1.0}
    path.write_text("this is not toml = = =\n")
    with pytest.raises(ValueError, match="set.toml"):
        slimo.read_parameter_file(path)
