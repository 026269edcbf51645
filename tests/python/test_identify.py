"""slimo.identify() and slimo.commission() return what the commands print with --json."""

import json

import pytest

import slimo
from conftest import expect_refused_as_cli


def test_identify_equals_the_cli(cli, tmp_path):
    log = tmp_path / "experiment.log"
    status, out, err = cli("identify", "--sil", "--set", "T_m=0.6", "--friction", "0.02",
                           "--json")
    assert status == 0, err
    result = slimo.identify(sil=True, set={"T_m": 0.6}, friction=0.02, candump=str(log))
    assert result == json.loads(out)
    assert abs(result["parameters"]["T_m"] - 0.6) < 0.012
    assert slimo.identify(log, kind="rigid")["parameters"] == result["parameters"]


def test_a_two_mass_axis_is_identified_as_the_cli_does(cli):
    status, out, err = cli("identify", "--sil", "--plant", "two-mass", "--set", "T_L=0.1",
                           "--json")
    assert status == 0, err
    result = slimo.identify(sil=True, plant="two-mass", set={"T_L": 0.1})
    assert result == json.loads(out)
    assert result["kind"] == "two-mass"
    assert abs(result["parameters"]["T_L"] - 0.1) < 0.005


def test_a_refused_identification_raises_with_what_to_change():
    with pytest.raises(slimo.NotIdentified, match="raise the amplitude"):
        slimo.identify(sil=True, set={"T_m": 1e9})


def test_a_bad_flag_raises_as_the_cli_refuses_it(cli):
    expect_refused_as_cli(cli, slimo.identify, ["identify", "--sil", "--kind", "three-mass"],
                          sil=True, kind="three-mass")


def test_commission_reports_its_verdict(cli):
    status, out, err = cli("commission", "--sil", "--set", "T_m=0.4", "--json")
    assert status == 0, err
    report = slimo.commission(sil=True, set={"T_m": 0.4})
    assert report["verdict"] == "commissioned"
    assert report["design"] == json.loads(out)["design"]


def test_commission_reports_in_si_as_the_cli(cli):
    status, out, err = cli("commission", "--sil", "--set", "T_m=0.4", "--units", "si", "--json")
    assert status == 0, err
    report = slimo.commission(sil=True, set={"T_m": 0.4}, units="si")
    assert report == json.loads(out)
    assert report["units"] == "si" and "step_rad" in report
