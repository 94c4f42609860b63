"""`sk.load` of URDF (with its closure file) and MJCF models: the mechanism `screwkit import`
makes of them, with the same mobility documents as the CLI's and errors located in the model."""

import pytest

import screwkit as sk
from conftest import cli_json

URDF = "graphs/interop/four-bar.urdf"
CLOSURES = "graphs/interop/four-bar.closures.toml"
MJCF = "graphs/interop/four-bar-connect.xml"


def test_urdf_with_closures_is_the_cli_mechanism():
    m = sk.load(URDF, closures=CLOSURES)
    assert m.mobility() == cli_json("mobility", URDF, "--closures", CLOSURES, "--json")
    assert m.mobility()["mobility"] == 1
    assert m.path == URDF


def test_mjcf_with_a_connect_has_mobility_one():
    m = sk.load(MJCF)
    assert m.mobility() == cli_json("mobility", MJCF, "--json")
    assert m.mobility()["mobility"] == 1
    assert isinstance(m.notes, list)


def test_a_graph_file_has_no_notes_and_takes_no_closures():
    assert sk.load("graphs/four-bar.toml").notes == []
    with pytest.raises(sk.GraphError) as e:
        sk.load("graphs/four-bar.toml", closures=CLOSURES)
    assert "--closures is for URDF models" in str(e.value)


def test_a_broken_model_is_located(tmp_path):
    text = open(MJCF).read().replace('type="hinge"', 'type="free"', 1)
    bad = tmp_path / "bad.xml"
    bad.write_text(text)
    with pytest.raises(sk.GraphError) as e:
        sk.load(str(bad))
    assert e.value.path == str(bad)
    assert e.value.line is not None and e.value.column is not None
