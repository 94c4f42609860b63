"""`screwkit export FILE --gltf OUT.glb`: every example graph's file passes the Khronos glTF
validator (`gltf-validator` from the npm registry, run with Node; scripts/test-python installs it
into target/node-tools), and the animation means what docs/export.md says: the bars of a body,
moved by its node's rotation and translation at the last sample, are where `screwkit solve`
puts that body's points at the motion's end value.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess

import numpy as np
import pytest

from conftest import REPO, cli

GRAPHS = sorted(p.name for p in (REPO / "graphs").glob("*.toml"))
VALIDATOR = os.environ.get(
    "GLTF_VALIDATOR", str(REPO / "target" / "node-tools" / "node_modules" / "gltf-validator")
)


def validate(files):
    r = subprocess.run(
        ["node", str(REPO / "tests" / "js" / "validate-gltf.js"), VALIDATOR, *map(str, files)],
        capture_output=True, text=True, check=False,
    )
    reports = [json.loads(line) for line in r.stdout.splitlines() if line.startswith("{")]
    assert len(reports) == len(files), f"validator: {r.stdout}{r.stderr}"
    return r.returncode, reports


def read_glb(path):
    data = path.read_bytes()
    magic, version, total = struct.unpack_from("<4sII", data, 0)
    assert (magic, version, total) == (b"glTF", 2, len(data))
    n, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    doc = json.loads(data[20 : 20 + n])
    rest = 20 + n
    bin_ = b""
    if rest < len(data):
        m, kind = struct.unpack_from("<I4s", data, rest)
        assert kind == b"BIN\0"
        bin_ = data[rest + 8 : rest + 8 + m]
    return doc, bin_


def accessor(doc, bin_, i):
    a = doc["accessors"][i]
    v = doc["bufferViews"][a["bufferView"]]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    x = np.frombuffer(bin_, dtype="<f4", count=a["count"] * width, offset=start)
    return x.reshape(a["count"], width) if width > 1 else x


def rotate(q, p):
    """Rotate points p by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    return p @ r.T


def test_every_example_passes_the_khronos_validator(tmp_path):
    files = []
    for g in GRAPHS:
        out = tmp_path / g.replace(".toml", ".glb")
        cli("export", f"graphs/{g}", "--gltf", str(out))
        files.append(out)
    motion = tmp_path / "four-bar-motion.glb"
    cli("export", "graphs/four-bar.toml", "--gltf", str(motion), "--input", "O2", "--from", "0",
        "--to", "1", "--duration", "2", "--steps", "40", "--profile", "cycloidal")
    files.append(motion)
    code, reports = validate(files)
    bad = [r for r in reports if r["errors"]]
    assert code == 0 and not bad, bad
    assert reports[-1]["animations"] == 1


@pytest.mark.parametrize("graph,joint,to", [("four-bar.toml", "O2", 1.0), ("slider-crank.toml", "O", 0.8)])
def test_the_animation_ends_where_solve_puts_the_points(graph, joint, to, tmp_path):
    out = tmp_path / "m.glb"
    steps = 24
    cli("export", f"graphs/{graph}", "--gltf", str(out), "--input", joint, "--from", "0",
        "--to", str(to), "--duration", "1.5", "--steps", str(steps))
    doc, bin_ = read_glb(out)
    (anim,) = doc["animations"]
    times = accessor(doc, bin_, anim["samplers"][0]["input"])
    assert len(times) == steps + 1 and abs(times[-1] - 1.5) < 1e-6
    solved = json.loads(cli("solve", f"graphs/{graph}", "--set", f"{joint}={to}", "--json").stdout)
    final = {}
    for ch in anim["channels"]:
        s = anim["samplers"][ch["sampler"]]
        final.setdefault(ch["target"]["node"], {})[ch["target"]["path"]] = accessor(doc, bin_, s["output"])[-1]
    assert final, "no moving body"
    # Every point of screwkit's solution is a vertex of its body's bars, moved by the node.
    model = json.loads(cli("export", f"graphs/{graph}", "--json").stdout)
    names = [n["name"] for n in doc["nodes"]]
    scale = float(model["conditioning"]["length_scale"])
    checked = 0
    for p in model["points"]:
        node = names.index(p["body"])
        mesh = doc["nodes"][node].get("mesh")
        trs = final.get(node)
        if mesh is None or trs is None:
            continue
        prim = doc["meshes"][mesh]["primitives"][0]
        v = np.asarray(accessor(doc, bin_, prim["attributes"]["POSITION"]), dtype=float)
        ref = np.asarray(p["position"])
        hit = np.argmin(np.linalg.norm(v - ref, axis=1))
        assert np.linalg.norm(v[hit] - ref) <= 1e-6 * scale, f"{p['id']} is no vertex"
        moved = rotate(np.asarray(trs["rotation"], dtype=float), v[hit]) + trs["translation"]
        want = np.asarray(solved["points"][p["id"]]["position"])
        assert np.linalg.norm(moved - want) <= 1e-5 * scale, f"{p['id']}: {moved} vs {want}"
        checked += 1
    assert checked >= 1
