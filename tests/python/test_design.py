"""slimo.design() returns what `slimo design --json` prints, and refuses what it refuses."""

import json

import pytest

import slimo
from conftest import expect_refused_as_cli


def cli_json(cli, *args):
    status, out, err = cli("design", "--json", *args)
    assert status == 0, err
    return json.loads(out)


def test_thesis_bench_equals_the_cli(cli):
    assert slimo.design() == cli_json(cli)


def test_two_mass_axis_equals_the_cli(cli):
    assert slimo.design(plant="two-mass") == cli_json(cli, "--plant", "two-mass")


def test_si_units_equal_the_cli(cli):
    got = slimo.design(plant="two-mass", units="si", i_max="2.5A")
    assert got == cli_json(cli, "--plant", "two-mass", "--units", "si", "--i-max", "2.5A")
    assert "units" in got and got != slimo.design(plant="two-mass", i_max="2.5A")


def test_keywords_are_the_flags(cli):
    got = slimo.design(structure="position", poles=[-90 + 70j], te=0.002, set={"T_m": 0.08},
                       speed_limit="fixed", n_max=0.5)
    assert got == cli_json(cli, "--structure", "position", "--poles=-90.0+70.0j", "--te",
                           "0.002", "--set", "T_m=0.08", "--speed-limit", "fixed",
                           "--n-max", "0.5")
    assert got != slimo.design(structure="position")


def test_bad_pole_list_raises_the_cli_message(cli):
    expect_refused_as_cli(cli, slimo.design, ["design", "--poles", "-80,abc"], poles="-80,abc")


def test_bad_flag_value_raises_value_error():
    with pytest.raises(ValueError, match="units"):
        slimo.design(units="furlongs")
