"""MuJoCo's inverse dynamics (mj_inverse) on `screwkit export FILE --mjcf` against `screwkit simulate
FILE --dynamics` along the same motion.

The export carries the bodies' mass properties (its `[[body]]` tables or `[structure]` members) and
the file's gravity. At every sample of screwkit's CSV, qpos, qvel and qacc of MuJoCo's joints (named
by the freedoms' labels) are set to screwkit's q, q̇, q̈ of every freedom and mj_inverse gives
qfrc_inverse. What is compared is the input's generalised force:

- An open chain (no equality constraints): qfrc_inverse of the input joint, less the input's
  armature times its acceleration (the export's drive inertia, which screwkit's model does not
  have), against screwkit's tau.
- A closed loop: MuJoCo closes the loops with connects and welds, and qfrc_inverse includes their constraint
  forces, which depend on MuJoCo's soft-constraint model. Projected onto the mechanism's velocity
  space they vanish: with u the joint rates of a unit input rate (screwkit's q̇ / q̇_input),
  J u = 0 for every connect and weld, so uᵀ qfrc_inverse = uᵀ (M q̈ + bias), the virtual power of the bodies'
  inertia and weight on that motion: the input's generalised force. The armature's share,
  armature · q̈_input, is taken off as above. Samples where the input is at rest (u undefined) are
  skipped.

The closure bodies and bodies without mass carry the export's negligible mass (1e-9 kg), which
bounds the agreement from below at about that relative size.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np


ROOT = Path(__file__).resolve().parents[2]

# (graph, input, travel): open and closed, planar and spatial, determinate and overconstrained;
# a graph without mass properties gets the default [structure] (tube masses).
SUITE = [
    ("pendulum.toml", "O", 1.0),
    ("slider-crank.toml", "O", 1.0),
    ("four-bar.toml", "O2", 1.0),
    ("bennett.toml", "J1", 0.3),
    ("tsdam-unit.toml", "O", 0.3),
]


def compare(mjcf, csv_path, input_label):
    """The largest difference of the input's generalised force, MuJoCo against screwkit."""
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    d = mujoco.MjData(m)
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    # The freedoms of chords closed by `connect`s have no MuJoCo joint: the projection below
    # needs only the joints there are (J u = 0 holds for the connects as for the welds).
    labels = [c[2:] for c in rows[0] if c.startswith("q:")
              and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, c[2:]) >= 0]
    qadr = [m.joint(lab).qposadr[0] for lab in labels]
    vadr = [m.joint(lab).dofadr[0] for lab in labels]
    if m.nq != len(labels) or m.nv != len(labels):
        sys.exit(f"MuJoCo has {m.nq} qpos / {m.nv} dofs, {len(labels)} of them screwkit freedoms")
    i_in = labels.index(input_label)
    armature = m.dof_armature[vadr[i_in]]
    closed = m.neq > 0

    worst, scale, compared = 0.0, 0.0, 0
    for r in rows:
        q = np.array([float(r[f"q:{lab}"]) for lab in labels])
        qd = np.array([float(r[f"qd:{lab}"]) for lab in labels])
        qdd = np.array([float(r[f"qdd:{lab}"]) for lab in labels])
        tau_sk = float(r[f"tau:{input_label}"])
        d.qpos[qadr] = q
        d.qvel[vadr] = qd
        d.qacc[vadr] = qdd
        mujoco.mj_inverse(m, d)
        f = d.qfrc_inverse[vadr]
        if closed:
            if abs(qd[i_in]) < 1e-9 * max(1.0, np.abs(qd).max()):
                continue
            u = qd / qd[i_in]
            tau_mj = float(u @ f)
        else:
            tau_mj = float(f[i_in])
        tau_mj -= armature * qdd[i_in]
        worst = max(worst, abs(tau_mj - tau_sk))
        scale = max(scale, abs(tau_sk))
        compared += 1
    return {
        "samples": compared,
        "closed": closed,
        "max_abs_difference": worst,
        "max_abs_tau": scale,
        "relative": worst / scale if scale > 0 else None,
        "mujoco": mujoco.__version__,
    }


def run_suite(screwkit, steps):
    """Export, simulate and compare every graph of SUITE; a markdown table."""
    lines = [
        f"| graph | input | loops | samples | max abs τ, screwkit | max abs Δτ | relative | agree (≤ 1e-6) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for graph, label, travel in SUITE:
            src = ROOT / "graphs" / graph
            text = src.read_text()
            if "[[body]]" not in text and "[structure]" not in text:
                text += "\n[structure]\n"
                graph = f"{graph} + [structure]"
            g = Path(tmp) / src.name
            g.write_text(text)
            xml, out = Path(tmp) / "m.xml", Path(tmp) / "m.csv"
            subprocess.run([screwkit, "export", str(g), "--mjcf", "--out", str(xml)], check=True)
            subprocess.run([screwkit, "simulate", str(g), "--input", label, "--from", "0", "--to", str(travel),
                            "--duration", "1", "--steps", str(steps), "--dynamics", "--out", str(out)],
                           check=True, capture_output=True)
            r = compare(xml, out, label)
            agree = r["relative"] is not None and r["relative"] <= 1e-6
            ok &= agree
            lines.append(f"| `{graph}` | `{label}` | {'closed (connects, welds)' if r['closed'] else 'open'} | {r['samples']} | "
                         f"{r['max_abs_tau']:.4g} | {r['max_abs_difference']:.2e} | {r['relative']:.1e} | {'yes' if agree else 'NO'} |")
    return "\n".join(lines), ok


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mjcf", nargs="?", help="the output of `screwkit export FILE --mjcf` (with mass properties)")
    ap.add_argument("csv", nargs="?", help="the output of `screwkit simulate FILE --input J … --dynamics`")
    ap.add_argument("--input", help="the driven freedom's label (the CSV's tau:ID)")
    ap.add_argument("--all", metavar="SCREWKIT", help="run the suite with this screwkit binary; print a markdown table")
    ap.add_argument("--steps", type=int, default=50, help="samples of each suite motion (quintic over 1 s)")
    a = ap.parse_args(argv)
    if a.all:
        table, ok = run_suite(a.all, a.steps)
        print(table)
        sys.exit(0 if ok else 1)
    if not (a.mjcf and a.csv and a.input):
        ap.error("give MJCF CSV --input J, or --all SCREWKIT")
    print(json.dumps(compare(a.mjcf, a.csv, a.input)))


if __name__ == "__main__":
    main()
