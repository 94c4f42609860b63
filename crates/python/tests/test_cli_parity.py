"""The Python results against the `screwkit` binary run as a subprocess: the same documents and
the same numbers, to the last digit."""

import csv
import io

import numpy as np
import pytest

import screwkit as sk
from conftest import cli, cli_json

# Small graphs: regular, overconstrained, singular, multi-freedom joints, a ring of modules.
MOBILITY_GRAPHS = [
    "graphs/four-bar.toml",
    "graphs/bennett.toml",
    "graphs/bennett-perturbed.toml",
    "graphs/sarrus.toml",
    "graphs/four-bar-change-point.toml",
    "graphs/rssr.toml",
    "graphs/tsdam-unit.toml",
]


@pytest.mark.parametrize("path", MOBILITY_GRAPHS)
def test_mobility_is_the_cli_document(path):
    assert sk.load(path).mobility() == cli_json("mobility", path, "--json")


def test_mobility_tolerance_and_params_are_the_clis():
    m = sk.load("graphs/tsdam-ring.toml", params={"units": 6})
    got = m.mobility(tolerance=1e-7)
    want = cli_json("mobility", "graphs/tsdam-ring.toml", "--param", "units=6", "--tolerance", "1e-7", "--json")
    assert got == want


@pytest.mark.parametrize(
    "path,sets",
    [
        ("graphs/four-bar.toml", {"O2": "90 deg"}),
        ("graphs/slider-crank.toml", None),
        ("graphs/bennett.toml", None),
    ],
)
def test_solve_to_dict_is_the_cli_document(path, sets):
    m = sk.load(path)
    sets = sets or {m.inputs[0]: 0.4}
    rates = {m.inputs[0]: 1.5}
    accels = {m.inputs[0]: -0.5}
    args = ["solve", path, "--json"]
    for flag, d in (("--set", sets), ("--rate", rates), ("--accel", accels)):
        for k, v in d.items():
            args += [flag, f"{k}={v}"]
    want = cli_json(*args)
    s = m.solve(set=sets, rate=rates, accel=accels)
    assert s.to_dict() == want
    for f, label in enumerate(m.freedoms):
        assert s.q[f] == want["joints"][label]["q"]
        assert s.qd[f] == want["joints"][label]["qd"]
        assert s.qdd[f] == want["joints"][label]["qdd"]
    for p in m.points:
        for key in ("position", "velocity", "acceleration"):
            assert list(s.point(p)[key]) == want["points"][p][key]


def test_simulate_is_the_cli_csv():
    args = dict(input="O2", start=0.0, stop="300 deg", duration=2.0, steps=40, profile="cycloidal")
    tr = sk.load("graphs/four-bar.toml").simulate(**args)
    out = cli(
        "simulate", "graphs/four-bar.toml", "--input", "O2", "--from", "0", "--to", "300deg",
        "--duration", "2", "--steps", "40", "--profile", "cycloidal",
    ).stdout
    assert tr.to_csv() == out
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 41
    freedoms = sk.load("graphs/four-bar.toml").freedoms
    for k, row in enumerate(rows):
        assert tr.t[k] == float(row["t"])
        for f, label in enumerate(freedoms):
            assert tr.q[k, f] == float(row[f"q:{label}"])
            assert tr.qd[k, f] == float(row[f"qd:{label}"])
            assert tr.qdd[k, f] == float(row[f"qdd:{label}"])
        p = tr.point("P")
        np.testing.assert_array_equal(p["position"][k], [float(row[c]) for c in ("x:P", "y:P", "z:P")])
        np.testing.assert_array_equal(p["velocity"][k], [float(row[c]) for c in ("vx:P", "vy:P", "vz:P")])
        np.testing.assert_array_equal(p["acceleration"][k], [float(row[c]) for c in ("ax:P", "ay:P", "az:P")])


def without_times(rows):
    return [{k: v for k, v in r.items() if k not in ("time_s", "solve_s")} for r in rows]


def test_sweep_mobility_rows_are_the_clis():
    rows = sk.sweep("graphs/tsdam-ring.toml", vary={"units": [6, 12, 18]}, task="mobility")
    want = cli_json("sweep", "graphs/tsdam-ring.toml", "--vary", "units=6,12,18", "--format", "json")
    assert without_times(rows) == without_times(want["rows"])
    assert [r["params"]["units"] for r in rows] == [6, 12, 18]
    assert all(r["time_s"] >= 0 for r in rows)


def test_sweep_solve_rows_with_failures_are_the_clis():
    # a = 0.1 is not a four-bar that assembles near the reference: a row with its error.
    vary = {"a": "0.03..0.05:3", "theta": ["50 deg", "70 deg"]}
    rows = sk.sweep("graphs/four-bar.toml", vary=vary, task="solve", set={"O2": "10 deg"})
    r = cli(
        "sweep", "graphs/four-bar.toml", "--vary", "a=0.03..0.05:3", "--vary", "theta=50deg,70deg",
        "--task", "solve", "--set", "O2=10deg", "--format", "json", check=False,
    )
    want = __import__("json").loads(r.stdout)
    assert len(rows) == 6
    assert without_times(rows) == without_times(want["rows"])


def test_sweep_failed_rows_are_the_clis():
    vary = {"c": [0.09, 0.5]}
    rows = sk.sweep("graphs/four-bar.toml", vary=vary)
    r = cli("sweep", "graphs/four-bar.toml", "--vary", "c=0.09,0.5", "--format", "json", check=False)
    want = __import__("json").loads(r.stdout)
    assert without_times(rows) == without_times(want["rows"])
    assert rows[1]["status"] != "ok" and rows[1]["error"]


def test_sensitivities_are_the_cli_ones():
    m = sk.load("graphs/four-bar.toml")
    s = m.solve(set={"O2": "90 deg"}, rate={"O2": 1.0}, sensitivity=["a", "c"])
    cli = cli_json("solve", "graphs/four-bar.toml", "--set", "O2=90deg", "--rate", "O2=1",
                   "--sensitivity", "a", "--sensitivity", "c", "--json")
    assert s.to_dict()["sensitivities"] == cli["sensitivities"]
    assert s.sensitivity("a") == cli["sensitivities"]["a"]
    with pytest.raises(KeyError):
        s.sensitivity("b")
    with pytest.raises(sk.GraphError):
        m.solve(set={"O2": 1.0}, sensitivity=["nope"])


def test_branch_is_the_cli_branch():
    # The flat parallelogram: two motion branches cross at the reference, and the crank alone
    # cannot tell them apart.
    path = "graphs/parallelogram-flat.toml"
    m = sk.load(path)
    branches = m.mobility()["branch_list"]
    assert len(branches) == 2
    with pytest.raises(sk.GraphError) as e:
        m.solve(set={"O2": 0.3})
    assert "cannot tell the motion branches apart" in str(e.value)
    for k in (1, 2):
        s = m.solve(set={"O2": 0.3}, branch=k)
        cli = cli_json("solve", path, "--set", "O2=0.3", "--branch", str(k), "--json")
        assert s.to_dict() == cli
    with pytest.raises(sk.GraphError):
        m.solve(set={"O2": 0.3}, branch=3)
