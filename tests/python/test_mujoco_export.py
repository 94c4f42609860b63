"""`screwkit export FILE --mjcf` loaded in real MuJoCo (the `mujoco` wheel from PyPI), for every
example graph in graphs/.

MuJoCo is the independent judge here: its compiler builds the model, its forward kinematics
places the sites, and its constraint rows (`efc_pos` of the equality constraints) measure how far
each closure is open. Checked, at the reference (qpos = 0) and at a configuration `screwkit
solve` computes (its joint values written into qpos):

- every site is on screwkit's point (to 1e-9 of the mechanism's length scale);
- every equality holds (`efc_pos` of every equality row within 1e-9 of the length scale, rad for
  a weld's rotation rows);
- each chord is closed by the lowest equality (the contract, shared/design/interop.md): a
  spherical joint by one `connect`, a revolute by two, anything else (or a chord carrying an
  input, which MuJoCo can only actuate as a joint) by a `weld`;
- the same equalities are violated when the tree joints are moved off the solution, so the check
  can fail.
"""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from conftest import REPO, cli, cli_json

GRAPHS = sorted(p.name for p in (REPO / "graphs").glob("*.toml"))

# Tolerance, relative to the mechanism's length scale: roundoff of the export's decimal numbers
# (shortest round-trip text, so exact) and of MuJoCo's and screwkit's forward kinematics.
REL_TOL = 1e-9

# Input moves tried, in turn, for the solved configuration (rad or m): the first that solves.
MOVES = (0.2, 0.1, -0.1, 0.03)


def equality_violation(m, d):
    """Largest |efc_pos| over MuJoCo's equality constraint rows (m; rad for weld rotations)."""
    mujoco.mj_forward(m, d)
    rows = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return float(np.abs(d.efc_pos[: d.nefc][rows]).max()) if rows.any() else 0.0


def apply_couplings(m, d):
    """A helical joint's slide follows its hinge through an <equality><joint> polynomial."""
    for i in range(m.neq):
        if m.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT and m.eq_obj2id[i] >= 0:
            c = m.eq_data[i]
            x = d.qpos[m.jnt_qposadr[m.eq_obj2id[i]]]
            d.qpos[m.jnt_qposadr[m.eq_obj1id[i]]] = sum(c[k] * x**k for k in range(5))


def expected_closures(model):
    """(connects, welds) the contract asks for, from the JSON export: the chords are the joints
    no tree entry crosses (a `fixed` chord, which has no freedom, is one too)."""
    in_tree = {t["joint"] for t in model["tree"]}
    inputs = set(model["inputs"])
    driven = {f["joint"] for f in model["freedoms"] if f["label"] in inputs}
    connects = welds = 0
    for j in model["joints"]:
        if j["id"] in in_tree:
            continue
        if j["id"] in driven or j["kind"] not in ("spherical", "revolute"):
            welds += 1
        else:
            connects += 1 if j["kind"] == "spherical" else 2
    return connects, welds


def solved_configuration(graph, model):
    """`screwkit solve` with every input moved, as (solve JSON, move), or None."""
    if not model["inputs"]:
        return None
    for branch in ([], ["--branch", "1"]):
        for move in MOVES:
            args = ["solve", f"graphs/{graph}", "--json", *branch]
            for label in model["inputs"]:
                args += ["--set", f"{label}={move}"]
            r = cli(*args, check=False)
            if r.returncode == 0:
                return json.loads(r.stdout), move
    return None


def set_qpos(m, d, joints):
    """qpos of every MuJoCo joint named after a freedom label; the count set."""
    d.qpos[:] = m.qpos0
    n = 0
    for label, v in joints.items():
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, label)
        if jid >= 0:
            d.qpos[m.jnt_qposadr[jid]] = v["q"] if isinstance(v, dict) else v
            n += 1
    apply_couplings(m, d)
    return n


def site_deviation(m, d, points):
    mujoco.mj_forward(m, d)
    return max(
        (float(np.abs(d.site(pid).xpos - np.asarray(p)).max()) for pid, p in points.items()),
        default=0.0,
    )


@pytest.mark.parametrize("graph", GRAPHS)
def test_export_loads_in_mujoco_with_sites_on_points_and_closures_holding(graph, tmp_path):
    model = cli_json("export", f"graphs/{graph}", "--json")
    xml = tmp_path / graph.replace(".toml", ".xml")
    cli("export", f"graphs/{graph}", "--mjcf", "--out", str(xml))
    m = mujoco.MjModel.from_xml_path(str(xml))
    d = mujoco.MjData(m)
    scale = float(model["conditioning"]["length_scale"])
    tol = REL_TOL * max(1.0, scale)

    # The lowest closures.
    types = [int(t) for t in m.eq_type]
    connects = types.count(int(mujoco.mjtEq.mjEQ_CONNECT))
    welds = types.count(int(mujoco.mjtEq.mjEQ_WELD))
    assert (connects, welds) == expected_closures(model), f"{graph}: connects, welds"
    assert m.nsite == len(model["points"])

    # The reference: qpos0.
    reference = {p["id"]: p["position"] for p in model["points"]}
    mujoco.mj_resetData(m, d)
    assert site_deviation(m, d, reference) <= tol, graph
    assert equality_violation(m, d) <= tol, graph

    solved = solved_configuration(graph, model)
    if solved is None:
        # Only a mechanism its inputs cannot drive from the reference may have no solved
        # configuration: immobile, singular there, or needing more inputs than it has.
        mob = cli_json("mobility", f"graphs/{graph}", "--json")
        assert (
            not model["inputs"]
            or mob["mobility"] == 0
            or mob["singular"]
            or mob["mobility"] > len(model["inputs"])
        ), f"{graph}: no input move in {MOVES} solves: {mob}"
        return
    s, move = solved
    n = set_qpos(m, d, s["joints"])
    assert n == m.njnt - sum(1 for j in range(m.njnt) if m.joint(j).name.endswith("~slide")), (
        f"{graph}: every MuJoCo joint is a freedom of screwkit's"
    )
    points = {pid: p["position"] for pid, p in s["points"].items()}
    dev, viol = site_deviation(m, d, points), equality_violation(m, d)
    assert dev <= tol, f"{graph}: sites {dev:.3e} m from screwkit's points at input {move}"
    assert viol <= tol, f"{graph}: equalities violated by {viol:.3e} at input {move}"

    # Off the solution (every joint moved a little more), the closures are open: the check
    # above can fail.
    if m.neq > sum(1 for t in types if t == int(mujoco.mjtEq.mjEQ_JOINT)):
        off = {k: v["q"] + 0.05 * (1 + i % 3) for i, (k, v) in enumerate(s["joints"].items())}
        set_qpos(m, d, off)
        assert equality_violation(m, d) > 1e3 * tol, f"{graph}: closures hold anywhere?"


def test_every_example_graph_is_checked():
    # The parametrisation is over the directory: a graph added later is checked without edits.
    assert len(GRAPHS) >= 20 and "tsdam-ring.toml" in GRAPHS
