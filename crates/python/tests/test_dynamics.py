"""`solve(dynamics=True)` against `screwkit solve --dynamics --json` run as a subprocess: the same
drive forces, energies and joint wrenches (exact, minimum-norm and compliant), to the last digit;
and the CLI's error where a file has no mass properties."""

import math
import pathlib

import pytest

import screwkit as sk
from conftest import cli, cli_json


def bennett_with_structure(tmp_path):
    """Bennett's linkage with tube members (their masses and stiffness) and an oblique gravity:
    overconstrained, so its joint wrenches are the compliant ones."""
    text = pathlib.Path("graphs/bennett.toml").read_text()
    text += (
        "\n[dynamics]\ngravity = [1.5, -9.0, 2.0]\n"
        '\n[structure]\nsection = { tube = { outer = "30 mm", wall = "2 mm" } }\n'
    )
    p = tmp_path / "bennett-structure.toml"
    p.write_text(text)
    return str(p)


def cli_args(path, sets, rates, accels):
    args = ["solve", path, "--json", "--dynamics"]
    for flag, d in (("--set", sets), ("--rate", rates), ("--accel", accels)):
        for k, v in d.items():
            args += [flag, f"{k}={v}"]
    return args


@pytest.mark.parametrize(
    "path,value,method",
    [
        ("graphs/pendulum.toml", 0.7, "exact"),
        # Planar linkages are overconstrained in space (out-of-plane redundant constraints):
        # without a [structure], minimum-norm.
        ("graphs/four-bar.toml", "90 deg", "minimum_norm"),
        ("graphs/slider-crank.toml", 0.4, "minimum_norm"),
        (None, 0.6, "compliant"),
    ],
)
def test_dynamics_is_the_cli_document(tmp_path, path, value, method):
    path = path or bennett_with_structure(tmp_path)
    m = sk.load(path)
    x = m.inputs[0]
    sets, rates, accels = {x: value}, {x: 1.5}, {x: -0.5}
    want = cli_json(*cli_args(path, sets, rates, accels))
    s = m.solve(set=sets, rate=rates, accel=accels, dynamics=True)
    assert s.to_dict() == want
    d = s.dynamics
    for key in ("tau", "kinetic", "potential", "power", "reactions", "reactions_rank"):
        assert d[key] == want[key]
    assert set(d) == {"tau", "kinetic", "potential", "power", "reactions", "reactions_rank"}
    assert {r["method"] for r in d["reactions"].values()} == {method}
    assert math.isfinite(d["tau"][x]) and d["kinetic"] > 0.0
    if method == "compliant":
        # The rigid-body minimum-norm wrench is kept beside the compliant one.
        assert all("minimum_norm" in r for r in d["reactions"].values())
        assert d["reactions_rank"]["states_of_self_stress"] == 3


def test_without_dynamics_there_is_none():
    s = sk.load("graphs/four-bar.toml").solve(set={"O2": 1.0})
    assert s.dynamics is None
    assert "tau" not in s.to_dict()


def test_a_file_without_mass_is_the_clis_graph_error():
    m = sk.load("graphs/bennett.toml")
    with pytest.raises(sk.GraphError) as info:
        m.solve(set={"J1": 0.3}, dynamics=True)
    r = cli("solve", "graphs/bennett.toml", "--set", "J1=0.3", "--dynamics", check=False)
    assert r.returncode == 2
    assert str(info.value) in r.stderr
    assert "--dynamics needs mass properties" in str(info.value)
