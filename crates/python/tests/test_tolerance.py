"""`sk.tolerance`: the document of `screwkit tolerance --json`, the Monte Carlo beside the first
order within its sampling error, and errors as exceptions. The covariance itself is checked
against the four-bar's closed form in crates/api/tests/tolerance.rs; the Dask path in
test_dask.py."""

import math

import pytest

import screwkit as sk
from conftest import cli_json

SIGMA = {"a": "0.1 mm", "c": "0.05 mm"}


def test_the_document_is_the_cli_json():
    doc = sk.tolerance(
        "graphs/four-bar.toml", SIGMA, set={"O2": "90 deg"}, samples=300, seed=5, jobs=2
    )
    cli = cli_json(
        "tolerance", "graphs/four-bar.toml", "--set", "O2=90deg",
        "--sigma", "a=0.1mm", "--sigma", "c=0.05mm",
        "--samples", "300", "--seed", "5", "--json",
    )
    assert doc == cli


def test_monte_carlo_agrees_with_the_first_order():
    n = 2000
    doc = sk.tolerance("graphs/four-bar.toml", SIGMA, points=["P"], set={"O2": 1.0},
                       samples=n, seed=11)
    first, mc = doc["first_order"][0], doc["monte_carlo"]["points"][0]
    assert doc["monte_carlo"]["failed"] == 0
    # A standard deviation's relative sampling error is 1/sqrt(2(n-1)); four of them.
    allowed = 4 / math.sqrt(2 * (n - 1))
    for axis in (0, 1):
        assert abs(mc["std"][axis] / first["std"][axis] - 1) < allowed


def test_errors_are_exceptions_with_the_cli_message():
    with pytest.raises(sk.GraphError) as e:
        sk.tolerance("graphs/four-bar.toml", {"zz": "1 mm"})
    assert "no param `zz`" in str(e.value)
    assert "the params of this file are" in e.value.help
    with pytest.raises(TypeError):
        sk.tolerance("graphs/four-bar.toml", {"a": [1]})
    with pytest.raises(sk.GraphError):
        sk.tolerance("graphs/four-bar.toml", {"a": "0.1 mm"}, points=["Q"])
