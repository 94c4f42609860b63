"""OpenSees against `screwkit structure` on the same frame models, through
`screwkit export FILE --opensees` (an OpenSeesPy script that prints its results as JSON).

For each model: write the script, run it and `screwkit structure FILE --json` (each --repeat
times, after a warm-up run), and compare per load case the six displacements of every anchor
(relative to the case's largest translation and largest rotation) and every natural frequency
(relative to itself), to --tolerance (1e-6). Reported: both wall times (the whole command, the
process start and file reading included), the script's own analysis time (model built, every
case solved, the modes), and the largest differences. One JSON object on stdout.

Models (relative to the repository root):
  portal      graphs/portal-frame.toml as it is (Euler-Bernoulli, latched joints)
  tsdam-unit  graphs/tsdam-unit-latched.toml with the [structure] table below (Timoshenko tubes,
              19 revolutes about y left free, a knee load and self-weight)
  ring24      graphs/tsdam-ring-latched.toml at units = 24 and elements = 8 (issue 14's size:
              4,944 nodes, 4,608 elements), held at hubB#1 as the file says; 10 modes
  ring24-hubs the same ring resting on every bottom hub (Q2_L9#k held in all six freedoms, as
              the study in crates/deployable does): held at one corner the ring is so soft (its
              scaled stiffness has a smallest eigenvalue near 1e-12 of its largest) that two
              correct codes may differ in the 5th digit; on its hubs it is well conditioned
"""

from __future__ import annotations

import argparse
import re
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent

# The TSDAM unit as a structure: 50 x 3 mm Al 7075-T6 tubes (a light representative section:
# the paper gives none), 4 elements a member, the pins free, a 1 kN knee load and 1 g.
UNIT_STRUCTURE = """
[structure]
material = "al7075-t6"
section = { tube = { outer = "50 mm", wall = "3 mm" } }
elements = 4

[[structure.load]]
case = "knee"
at = "B"
force = [200, 300, -1000]

[[structure.load]]
case = "1g"
acceleration = [0, 0, -9.80665]
"""


RING_UNITS, RING_ELEMENTS, RING_MODES = 24, 8, 10


def ring_text(on_hubs):
    """graphs/tsdam-ring-latched.toml at RING_UNITS units and RING_ELEMENTS elements a member,
    optionally resting on every bottom hub."""
    text = (ROOT / "graphs" / "tsdam-ring-latched.toml").read_text()
    for old, new in ((r"^units = 12 ", f"units = {RING_UNITS} "), (r"^elements = 4$", f"elements = {RING_ELEMENTS}")):
        text, count = re.subn(old, new, text, count=1, flags=re.M)
        if count != 1:
            raise RuntimeError(f"tsdam-ring-latched.toml: no line {old!r} to change")
    if on_hubs:
        text += "".join(f'\n[[structure.support]]\nat = "Q2_L9#{k}"\nfix = "all"\n'
                        for k in range(2, RING_UNITS + 1))
    return text


def models(work: Path, ring_modes=RING_MODES):
    """(name, graph file, description, modes) of every compared model (modes None: --modes)."""
    unit = work / "tsdam-unit-structure.toml"
    unit.write_text((ROOT / "graphs" / "tsdam-unit-latched.toml").read_text() + UNIT_STRUCTURE)
    ring = work / "tsdam-ring-24.toml"
    ring.write_text(ring_text(False))
    hubs = work / "tsdam-ring-24-hubs.toml"
    hubs.write_text(ring_text(True))
    where = f"units = {RING_UNITS}, elements = {RING_ELEMENTS} (opensees_peer.py)"
    return [
        ("portal", ROOT / "graphs" / "portal-frame.toml", "graphs/portal-frame.toml", None),
        ("tsdam-unit", unit, "graphs/tsdam-unit-latched.toml + [structure] (opensees_peer.py)", None),
        ("ring24", ring, f"graphs/tsdam-ring-latched.toml, {where}, held at hubB#1", ring_modes),
        ("ring24-hubs", hubs, f"graphs/tsdam-ring-latched.toml, {where}, on every bottom hub", ring_modes),
    ]


def timed(cmd, repeat, timeout):
    """Run `cmd` once to warm up, then `repeat` times: (stdout of the last, wall times)."""
    times, out = [], None
    for k in range(repeat + 1):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        dt = time.perf_counter() - t0
        if p.returncode != 0:
            err = " ".join(p.stderr.strip().splitlines()[-3:])
            raise RuntimeError(f"{' '.join(map(str, cmd))}: exit {p.returncode}: {err}")
        if k > 0:
            times.append(dt)
        out = p.stdout
    return out, times


def json_line(text):
    """The JSON object among the lines (OpenSees prints a line of its own at exit)."""
    return json.loads(next(line for line in text.splitlines() if line.startswith("{")))


def compare(ops, sk):
    """Largest relative differences: translations, rotations (per case, relative to the case's
    largest of each), frequencies (each relative to screwkit's)."""
    worst = {"displacement": 0.0, "rotation": 0.0, "frequency": 0.0}
    where = {}
    if [c["case"] for c in ops["cases"]] != [c["case"] for c in sk["cases"]]:
        raise RuntimeError("the script's load cases are not screwkit's")
    for oc, sc in zip(ops["cases"], sk["cases"]):
        for kind in ("displacement", "rotation"):
            scale = max(abs(x) for a in sc["anchors"].values() for x in a[kind])
            for aid, a in sc["anchors"].items():
                for x, y in zip(oc["anchors"][aid][kind], a[kind]):
                    d = abs(x - y) / scale if scale > 0 else abs(x - y)
                    if d >= worst[kind]:
                        worst[kind], where[kind] = d, f"case {sc['case']}, anchor {aid}"
    if len(ops["modes"]) != len(sk["modes"]):
        raise RuntimeError(f"{len(ops['modes'])} OpenSees modes for {len(sk['modes'])}")
    for k, (om, sm) in enumerate(zip(ops["modes"], sk["modes"])):
        d = abs(om["frequency"] - sm["frequency"]) / sm["frequency"]
        if d >= worst["frequency"]:
            worst["frequency"], where["frequency"] = d, f"mode {k + 1}"
    return worst, where


def one(name, file, desc, modes, a, work):
    exe = a.screwkit
    modes = a.modes if modes is None else modes
    script = work / f"{name}-opensees.py"
    subprocess.run([exe, "export", str(file), "--opensees", "--modes", str(modes), "--out", str(script)],
                   cwd=ROOT, check=True, capture_output=True, timeout=a.timeout)
    # Interleaved, so that both see the same machine load.
    sk_out, sk_times = timed([exe, "structure", str(file), "--modes", str(modes), "--json"], 0, a.timeout)
    ops_out, ops_times = timed([sys.executable, str(script)], 0, a.timeout)
    sk_times, ops_times = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        subprocess.run([exe, "structure", str(file), "--modes", str(modes), "--json"], cwd=ROOT,
                       capture_output=True, timeout=a.timeout, check=True)
        sk_times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, timeout=a.timeout,
                       check=True)
        ops_times.append(time.perf_counter() - t0)
    sk, ops = json.loads(sk_out), json_line(ops_out)
    worst, where = compare(ops, sk)
    return {
        "model": name, "file": desc, "nodes": sk["nodes"], "elements": sk["elements"],
        "dofs": sk["dofs"], "cases": len(sk["cases"]), "modes": len(sk["modes"]),
        "opensees": ops["opensees"],
        "screwkit_s": statistics.mean(sk_times), "opensees_s": statistics.mean(ops_times),
        "opensees_analysis_s": ops["time_s"]["total"], "repeat": a.repeat,
        "worst": worst, "where": where,
        "agree": all(v <= a.tolerance for v in worst.values()), "tolerance": a.tolerance,
        "frequencies_hz": [m["frequency"] for m in sk["modes"]],
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--screwkit", default=str(ROOT / "target" / "release" / "screwkit"))
    ap.add_argument("--work", default=str(ROOT / "target" / "peers"), help="where scripts and models go")
    ap.add_argument("--modes", type=int, default=6)
    ap.add_argument("--ring-modes", type=int, default=RING_MODES,
                    help="modes of the two 24-unit rings (0: statics only; OpenSeesPy's eigen "
                    "has only the band -genBandArpack and the dense -fullGenLapack, and with 10 "
                    "modes it did not finish the ring in 30 min, at 16 GB resident)")
    ap.add_argument("--repeat", type=int, default=5, help="timed runs of each command after a warm-up")
    ap.add_argument("--tolerance", type=float, default=1e-6)
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--models", nargs="*", help="only these models (default: all)")
    a = ap.parse_args(argv)
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    results, errors = [], {}
    for name, file, desc, modes in models(work, a.ring_modes):
        if a.models and name not in a.models:
            continue
        try:
            results.append(one(name, file, desc, modes, a, work))
        except (RuntimeError, subprocess.SubprocessError, OSError, ValueError, StopIteration) as e:
            errors[name] = str(e)
    print(json.dumps({"results": results, "errors": errors}))


if __name__ == "__main__":
    main()
