"""Peers in the same run: screwkit against a NumPy/SciPy implementation of its algorithm and
against MuJoCo, on the TSDAM ring, with agreement checks. Started by `benches/peers/run`, which
prepares the venv and the release build first; see `run --help`.

For each ring size N (graphs/tsdam-ring.toml --param units=N: 25 N joints, input O#1):
  mobility        numpy_peer: rank of the dense conditioned screw matrix by SVD
  position        numpy_peer: one Newton corrector from the reference, input at 0.01 rad
  trajectory1000  numpy_peer: quintic 0 -> 0.3 rad over 1 s at 1001 instants, Newton + velocity +
                  acceleration at each; MuJoCo: 1000 mj_step of the exported MJCF, input servoed
screwkit's times are criterion's mean (target/criterion/<task>/tsdam-ring/<N>/new/estimates.json,
mean.point_estimate) from `cargo bench --bench solver`, when that bench exists.
Agreement: the same mobility as `screwkit mobility --json`; point positions within 1e-6 m of
`screwkit solve FILE --param units=N --set O#1=V --json` after the same motion.

Then the frame models (opensees_peer.py): `screwkit structure FILE --json` against OpenSees
running `screwkit export FILE --opensees` on the portal frame and the TSDAM unit, displacements
and frequencies within 1e-6 relative (--structure-only runs just these and rewrites only their
section of results.md).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
GRAPH = "graphs/tsdam-ring.toml"
INPUT = "O#1"
POSITION_VALUE = 0.01
TRAJECTORY_TO = 0.3
TOLERANCE_M = 1e-6
TASKS = ["mobility", "position", "trajectory1000"]



# How a MuJoCo run's loop drift was measured (mujoco_peer.py).
MEASURE = {
    "screwkit": "screwkit's loop residual at MuJoCo's qpos",
    "mujoco": "MuJoCo's equality violation efc_pos at its qpos: connects close the chords",
}

def log(msg):
    print(f"[peers {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def sh(cmd, timeout=None, env=None, cwd=ROOT):
    """Run a command; (ok, stdout, stderr or reason, seconds)."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return False, "", f"timed out after {timeout:.0f} s", time.perf_counter() - t0
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        err = [e.strip(" │×") for e in p.stderr.strip().splitlines() if e.strip(" │×")]
        # a Python traceback ends with the error; a screwkit diagnostic starts with it
        keep = err[-1:] if err and err[0].startswith("Traceback") else err[:3]
        return False, p.stdout, f"exit {p.returncode}: " + " ".join(keep), dt
    return True, p.stdout, p.stderr, dt


def fmt_time(s):
    if s is None:
        return "n/a"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    return f"{s * 1e6:.1f} µs"


def max_point_deviation(points, solved):
    """Largest coordinate difference between {id: [x, y, z]} and solve's points (m)."""
    worst = 0.0
    for pid, p in solved["points"].items():
        q = points[pid]
        worst = max(worst, *(abs(a - b) for a, b in zip(q, p["position"])))
    return worst


# ---------------------------------------------------------------------------------------------
# screwkit's times from criterion


def solver_bench_present():
    cargo = (ROOT / "Cargo.toml").read_text()
    return (ROOT / "benches" / "solver.rs").exists() and re.search(r'name\s*=\s*"solver"', cargo)


def run_criterion(sizes, started, env):
    """{(task, units): seconds or None}, and a note per missing value."""
    times, notes = {}, {}
    if not solver_bench_present():
        for t in TASKS:
            for n in sizes:
                times[(t, n)] = None
                notes[(t, n)] = "benches/solver.rs not present"
        return times, notes
    regex = f"^({'|'.join(TASKS)})/tsdam-ring/({'|'.join(str(n) for n in sizes)})$"
    env = dict(env)
    env.setdefault("SCREWKIT_BENCH_MAX_JOINTS", str(25 * max(sizes)))  # skip building larger models
    log(f"cargo bench --bench solver -- '{regex}'")
    ok, out, err, dt = sh(["cargo", "bench", "--bench", "solver", "--", regex], env=env)
    log(f"criterion: {'done' if ok else 'FAILED: ' + err} in {dt:.0f} s")
    for t in TASKS:
        for n in sizes:
            f = ROOT / "target" / "criterion" / t / "tsdam-ring" / str(n) / "new" / "estimates.json"
            if not ok:
                times[(t, n)], notes[(t, n)] = None, "cargo bench failed"
            elif not f.exists():
                times[(t, n)], notes[(t, n)] = None, f"no {f.relative_to(ROOT)}"
            elif f.stat().st_mtime < started:
                times[(t, n)], notes[(t, n)] = None, "estimates.json not written by this run"
            else:
                times[(t, n)] = json.loads(f.read_text())["mean"]["point_estimate"] * 1e-9
    return times, notes


# ---------------------------------------------------------------------------------------------


def one_size(n, a, work, peer_env):
    exe = str(ROOT / "target" / "release" / "screwkit")
    param = ["--param", f"units={n}"]
    res = {"units": n, "joints": None, "errors": {}}
    js, xml = work / f"ring-{n}.json", work / f"ring-{n}.xml"
    ok, out, err, _ = sh([exe, "export", GRAPH, *param, "--json"], timeout=a.timeout)
    if not ok:
        res["errors"]["export"] = f"screwkit export --json: {err}"
        return res
    js.write_text(out)
    res["joints"] = len(json.loads(out)["freedoms"])  # every ring joint is a revolute: 1 freedom
    ok, out, err, _ = sh([exe, "export", GRAPH, *param, "--mjcf"], timeout=a.timeout)
    if ok:
        xml.write_text(out)
    else:
        res["errors"]["mjcf"] = f"screwkit export --mjcf: {err}"

    log(f"N={n}: screwkit mobility / solve for the agreement checks")
    ok, out, err, dt = sh([exe, "mobility", GRAPH, *param, "--json"], timeout=a.timeout)
    res["sk_mobility"] = json.loads(out)["mobility"] if ok else None
    if not ok:
        res["errors"]["sk_mobility"] = f"screwkit mobility: {err}"
    for key, v in (("solve_position", POSITION_VALUE), ("solve_trajectory", TRAJECTORY_TO)):
        path = work / f"ring-{n}-solve-{v}.json"
        ok, out, err, dt = sh([exe, "solve", GRAPH, *param, "--set", f"{INPUT}={v}", "--json"], timeout=a.timeout)
        if ok:
            path.write_text(out)
            res[key] = json.loads(out)
            log(f"N={n}: screwkit solve {INPUT}={v} in {dt:.1f} s")
        else:
            res[key] = None
            res["errors"][key] = f"screwkit solve --set {INPUT}={v}: {err}"
            log(f"N={n}: screwkit solve {INPUT}={v}: {err}")

    py = peer_python(a)
    log(f"N={n}: numpy peer ({', '.join(TASKS)})")
    cmd = [py, str(HERE / "numpy_peer.py"), str(js), "--tasks", ",".join(TASKS)]
    if n <= 50:
        cmd.append("--selfcheck")
    ok, out, err, dt = sh(cmd, timeout=a.peer_timeout, env=peer_env)
    res["numpy"] = json.loads(out) if ok else None
    if not ok:
        res["errors"]["numpy"] = f"numpy peer: {err}"
    log(f"N={n}: numpy peer {'done' if ok else 'FAILED: ' + err} in {dt:.0f} s")

    if xml.exists():
        log(f"N={n}: MuJoCo, 1000 steps")
        cmd = [py, str(HERE / "mujoco_peer.py"), str(xml), str(js), "--to", str(TRAJECTORY_TO),
               "--max-seconds", str(a.mujoco_seconds)]
        if res.get("solve_trajectory"):
            cmd += ["--solved", str(work / f"ring-{n}-solve-{TRAJECTORY_TO}.json")]
        # cwd: MuJoCo writes its warnings to MUJOCO_LOG.TXT in the working directory
        ok, out, err, dt = sh(cmd, timeout=a.peer_timeout, env=peer_env, cwd=work)
        res["mujoco"] = json.loads(out) if ok else None
        if not ok:
            res["errors"]["mujoco"] = f"MuJoCo peer: {err}"
        log(f"N={n}: MuJoCo {'done' if ok else 'FAILED: ' + err} in {dt:.0f} s")
    return res


def rows_for(res, sk_times, sk_notes):
    n = res["units"]
    size = f"{n} ({res['joints']})" if res["joints"] else f"{n}"
    rows = []
    npr = res.get("numpy") or {}
    err = res["errors"]

    def skt(task):
        t = sk_times.get((task, n))
        return t, (fmt_time(t) if t is not None else f"n/a ({sk_notes.get((task, n), '?')})")

    def ratio(peer, sk):
        return f"{peer / sk:.1f}" if peer is not None and sk is not None else "n/a"

    # mobility
    t, ts = skt("mobility")
    p = npr.get("mobility")
    if p is None:
        agree = "n/a"
    elif res.get("sk_mobility") is None:
        agree = f"not checked (numpy: {p['mobility']}; {err.get('sk_mobility', 'no screwkit mobility')})"
    else:
        same = p["mobility"] == res["sk_mobility"]
        agree = f"{'yes' if same else 'NO'} (numpy {p['mobility']}, screwkit {res['sk_mobility']})"
    rows.append(["mobility", size, "NumPy/SciPy (dense SVD)", fmt_time(p and p["mean_s"]), ts,
                 ratio(p and p["mean_s"], t), agree if p else f"n/a ({err.get('numpy', err.get('export', ''))})"])

    # position
    t, ts = skt("position")
    p = npr.get("position")
    agree = "n/a"
    if p is not None:
        if res.get("solve_position"):
            dev = max_point_deviation(p["points"], res["solve_position"])
            agree = f"{'yes' if dev <= TOLERANCE_M else 'NO'} (max dev {dev:.1e} m)"
        else:
            agree = f"not checked ({err.get('solve_position', '')})"
    else:
        agree = f"n/a ({err.get('numpy', err.get('export', ''))})"
    rows.append(["position", size, "NumPy/SciPy (sparse)", fmt_time(p and p["mean_s"]), ts,
                 ratio(p and p["mean_s"], t), agree])

    # trajectory: numpy
    t, ts = skt("trajectory1000")
    p = npr.get("trajectory1000")
    if p is not None:
        if res.get("solve_trajectory"):
            dev = max_point_deviation(p["points"], res["solve_trajectory"])
            agree = f"{'yes' if dev <= TOLERANCE_M else 'NO'} (max dev {dev:.1e} m)"
        else:
            agree = f"not checked ({err.get('solve_trajectory', '')})"
    else:
        agree = f"n/a ({err.get('numpy', err.get('export', ''))})"
    rows.append(["trajectory1000", size, "NumPy/SciPy (sparse)", fmt_time(p and p["mean_s"]), ts,
                 ratio(p and p["mean_s"], t), agree])

    # trajectory: MuJoCo
    mj = res.get("mujoco")
    if mj is not None and mj["steps_done"] < mj["steps"]:
        k = mj["steps_done"]
        extra = f"loop drift {mj['loop_drift_final']:.1e} at step {k}, input lag {mj['input_lag']:.1e} rad"
        rows.append(["trajectory1000", size, f"MuJoCo {mj['mujoco']} (1000 steps)",
                     f"stopped: {k} steps in {fmt_time(mj['time_s'])} ({fmt_time(mj['time_s'] / k)}/step)", ts,
                     "n/a (incomplete)", f"not checked (stopped after {k} of {mj['steps']} steps; {extra})"])
    elif mj is not None:
        extra = f"loop drift {mj['loop_drift_final']:.1e}, input lag {mj['input_lag']:.1e} rad"
        if "site_deviation" in mj:
            dev = mj["site_deviation"]
            agree = f"{'yes' if dev <= TOLERANCE_M else 'NO'} (max dev {dev:.1e} m; {extra})"
        else:
            agree = f"not checked ({err.get('solve_trajectory', '')}; {extra})"
        rows.append(["trajectory1000", size, f"MuJoCo {mj['mujoco']} (1000 steps)", fmt_time(mj["time_s"]), ts,
                     ratio(mj["time_s"], t), agree])
    else:
        rows.append(["trajectory1000", size, "MuJoCo", "n/a", ts, "n/a",
                     f"n/a ({err.get('mujoco', err.get('mjcf', err.get('export', '')))})"])
    return rows


STRUCTURE_HEADING = "## Frame models: `screwkit structure` against OpenSees"
INVERSE_HEADING = "## Inverse dynamics: `screwkit simulate --dynamics` against MuJoCo's `mj_inverse`"


def inverse_section(a, peer_env):
    """inverse_peer.py's suite with the release binary, as a markdown section."""
    screwkit = ROOT / "target" / "release" / "screwkit"
    py = peer_python(a)
    r = subprocess.run([py, str(HERE / "inverse_peer.py"), "--all", str(screwkit)], env=peer_env,
                       capture_output=True, text=True, timeout=a.peer_timeout)
    body = r.stdout.strip() if r.stdout.strip() else f"failed: {r.stderr.strip()[-400:]}"
    flags = " --inverse-only" if a.inverse_only else ""
    return f"""{INVERSE_HEADING}

`benches/peers/run{flags}` on {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}: the input's generalised
force along a quintic motion over 1 s (50 steps), MuJoCo's `mj_inverse` at screwkit's q, q̇, q̈ of every
freedom on `screwkit export --mjcf` (which carries the bodies' inertias and gravity) against the
`tau:` column of `screwkit simulate --dynamics` (`inverse_peer.py`).

{body}

- Open chain: MuJoCo's `qfrc_inverse` of the input joint. Closed loops: MuJoCo closes them with welds,
  whose constraint forces are in `qfrc_inverse` and depend on its soft-constraint model; the input's
  force is `qfrc_inverse` projected onto the mechanism's velocity space, uᵀ qfrc_inverse with u the joint
  rates of a unit input rate (screwkit's q̇ / q̇_input), on which the welds do no work (J u = 0). Both
  less the exported armature × q̈ of the input (a drive inertia screwkit's model does not have).
- The export gives bodies without mass and the chords' closure bodies 1e-9 kg (MuJoCo refuses a
  massless moving body): the agreement of the closed loops, 1e-10 to 1e-8, is at that level; the
  open pendulum agrees to roundoff.
"""



def run_structure(a, peer_env):
    """opensees_peer.py's results, or None and the reason."""
    exe = str(ROOT / "target" / "release" / "screwkit")
    log("frame models: screwkit structure and OpenSees (opensees_peer.py)")
    ok, out, err, dt = sh([peer_python(a), str(HERE / "opensees_peer.py"), "--screwkit", exe,
                           "--repeat", str(a.structure_repeat)],
                          timeout=a.peer_timeout, env=peer_env)
    log(f"frame models {'done' if ok else 'FAILED: ' + err} in {dt:.0f} s")
    return (json.loads(out), None) if ok else (None, err)


def structure_section(res, err, started_note):
    head = ["model", "nodes / elements (dofs)", "cases, modes", "OpenSees (command)",
            "OpenSees (analysis in-process)", "screwkit structure (command)",
            "ratio OpenSees/screwkit (command)", "agree: max rel. diff. translations / rotations / frequencies"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * len(head)) + "|"]
    notes = []
    if res is None:
        notes.append(f"- not run: {err}")
    else:
        for r in res["results"]:
            w = r["worst"]
            agree = (f"{'yes' if r['agree'] else 'NO'} ({w['displacement']:.1e} / {w['rotation']:.1e} / "
                     f"{w['frequency']:.1e})")
            lines.append("| " + " | ".join([
                r["model"], f"{r['nodes']} / {r['elements']} ({r['dofs']})", f"{r['cases']}, {r['modes']}",
                fmt_time(r["opensees_s"]), fmt_time(r["opensees_analysis_s"]), fmt_time(r["screwkit_s"]),
                f"{r['opensees_s'] / r['screwkit_s']:.1f}", agree]) + " |")
            notes.append(f"- {r['model']}: `{r['file']}`; OpenSees {r['opensees']}; frequencies (Hz) "
                         + ", ".join(f"{f:.6g}" for f in r["frequencies_hz"])
                         + f"; largest differences at {', '.join(f'{k}: {v}' for k, v in r['where'].items())}.")
        for name, e in res["errors"].items():
            notes.append(f"- {name}: {e}")
    return f"""{STRUCTURE_HEADING}

{started_note}

{chr(10).join(lines)}

- The same model on both sides: `screwkit export FILE --opensees` writes the structure that
  `screwkit structure FILE` analyses (every element an `ElasticTimoshenkoBeam` with `-cMass`,
  whose consistent mass has the rotary inertia screwkit's has; Euler–Bernoulli members with
  infinite shear areas; joints as `equalDOF`, supports `fix`, self-weight `-beamUniform`).
- Times: the mean wall time of the whole command over {res['results'][0]['repeat'] if res and res['results'] else '?'} runs after a warm-up,
  the two commands alternating so that both see the same load (process start, reading and, for screwkit, the configuration solve and the equilibrium-matrix
  analysis included; Python's start and the OpenSeesPy import for OpenSees), and the script's
  own time to build the model, solve every case and find the modes. Ratio > 1: screwkit is faster.
  OpenSees solves each case with `UmfPack` and the modes with `eigen` on `BandGen` (the
  export's choices); screwkit runs single-threaded in the command.
- Agree: per case, every anchor's translation and rotation within 1e-6 of the case's largest
  (relative), and every frequency within 1e-6 of screwkit's.

{chr(10).join(notes)}
"""


def peer_python(a):
    return a.python or str(HERE / ".venv" / "bin" / "python")


def markdown_table(rows):
    head = ["task", "size: units (joints)", "peer", "peer time", "screwkit time", "ratio peer/screwkit", "agree"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * len(head)) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def machine():
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {cpu}, Linux {platform.release()}"


def versions(peer_env):
    py = str(HERE / ".venv" / "bin" / "python")
    ok, out, _, _ = sh([py, "-c", "import numpy, scipy, mujoco; print(numpy.__version__, scipy.__version__, mujoco.__version__)"], env=peer_env)
    v = out.split() if ok else ["?"] * 3
    ok, rustc, _, _ = sh(["rustc", "--version"])
    ok2, commit, _, _ = sh(["git", "rev-parse", "--short", "HEAD"])
    ok3, dirty, _, _ = sh(["git", "status", "--porcelain"])
    return {"numpy": v[0], "scipy": v[1], "mujoco": v[2], "python": platform.python_version(),
            "rustc": rustc.strip() if ok else "?",
            "commit": (commit.strip() + (" (with uncommitted changes)" if dirty.strip() else "")) if ok2 else "?"}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="benches/peers/run", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="only N = 20 (500 joints)")
    ap.add_argument("--sizes", default=None, help="comma-separated ring sizes (default 20,200)")
    ap.add_argument("--no-bench", action="store_true", help="skip cargo bench (screwkit times n/a)")
    ap.add_argument("--threads", type=int, default=None,
                    help="threads for the peers' BLAS and for screwkit's rayon (default: all cores)")
    ap.add_argument("--timeout", type=float, default=300, help="seconds for each screwkit command (default 300)")
    ap.add_argument("--mujoco-seconds", type=float, default=180,
                    help="stop MuJoCo's stepping after this much wall time (default 180; at 5,000 joints "
                         "a step takes about a second, the deep tree makes its constraint Jacobian dense)")
    ap.add_argument("--peer-timeout", type=float, default=900, help="seconds for each peer process (default 900)")
    ap.add_argument("--out", default=str(HERE / "results.md"), help="where to write the table (markdown)")
    ap.add_argument("--structure-only", action="store_true",
                    help="only the frame models against OpenSees; rewrites only that section of --out")
    ap.add_argument("--no-structure", action="store_true", help="skip the frame models against OpenSees")
    ap.add_argument("--structure-repeat", type=int, default=3,
                    help="timed runs of each frame model's two commands, interleaved, after a warm-up")
    ap.add_argument("--inverse-only", action="store_true",
                    help="only the inverse dynamics against MuJoCo's mj_inverse; rewrites only that section of --out")
    ap.add_argument("--python", default=None,
                    help="the interpreter with the peers' packages (default benches/peers/.venv/bin/python, made by run)")
    a = ap.parse_args(argv)
    sizes = [20] if a.quick else [int(s) for s in (a.sizes or "20,200").split(",")]
    started = time.time()
    load0 = os.getloadavg()[0]
    work = ROOT / "target" / "peers"
    work.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    peer_env = dict(os.environ)
    peer_env["PYTHONPATH"] = str(HERE)
    peer_env["PYTHONDONTWRITEBYTECODE"] = "1"  # no __pycache__ in the source tree
    if a.threads:
        for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            peer_env[k] = str(a.threads)
        env["RAYON_NUM_THREADS"] = str(a.threads)
        peer_env["RAYON_NUM_THREADS"] = str(a.threads)  # screwkit run by opensees_peer.py

    def structure_md():
        load0 = os.getloadavg()[0]
        res, err = run_structure(a, peer_env)
        (work / "structure.json").write_text(json.dumps(res if res is not None else {"error": err}))
        flags = (" --structure-only" if a.structure_only else "") + (f" --python {a.python}" if a.python else "")
        note = (f"`benches/peers/run{flags}` on "
                f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}, {machine()}; load average "
                f"{load0:.2f} at the start, {os.getloadavg()[0]:.2f} at the end (the cores are shared "
                f"with other jobs); threads: {a.threads or 'default (all cores)'}.")
        return structure_section(res, err, note)

    if a.inverse_only:
        section = inverse_section(a, peer_env)
        out = Path(a.out)
        old = out.read_text() if out.exists() else "# Peers in the same run\n\n"
        head, _, rest = old.partition(INVERSE_HEADING)
        # Keep a following section (the frame models) where it is.
        tail = rest[rest.find(STRUCTURE_HEADING):] if STRUCTURE_HEADING in rest else ""
        if not rest and STRUCTURE_HEADING in head:
            head, tail = head.split(STRUCTURE_HEADING)[0], STRUCTURE_HEADING + head.split(STRUCTURE_HEADING, 1)[1]
        out.write_text(head.rstrip() + "\n\n" + section.rstrip() + "\n" + ("\n" + tail if tail else ""))
        print(section)
        return

    if a.structure_only:
        section = structure_md()
        out = Path(a.out)
        old = out.read_text() if out.exists() else "# Peers in the same run\n\n"
        keep = old.split(STRUCTURE_HEADING)[0].rstrip() + "\n\n"
        # Keep the sections after the frame models' (a later "## " heading) where they are.
        rest = old.split(STRUCTURE_HEADING, 1)[1] if STRUCTURE_HEADING in old else ""
        tail = rest[rest.find("\n## ") + 1:] if "\n## " in rest else ""
        out.write_text(keep + section.rstrip() + "\n" + ("\n" + tail if tail else ""))
        print(section)
        return

    if a.no_bench:
        sk_times = {(t, n): None for t in TASKS for n in sizes}
        sk_notes = {(t, n): "--no-bench" for t in TASKS for n in sizes}
    else:
        sk_times, sk_notes = run_criterion(sizes, started, env)
    results = [one_size(n, a, work, peer_env) for n in sizes]
    rows = [r for res in results for r in rows_for(res, sk_times, sk_notes)]
    table = markdown_table(rows)
    load1 = os.getloadavg()[0]
    v = versions(peer_env)
    elapsed = time.time() - started
    (work / "results.json").write_text(json.dumps({"results": results, "screwkit_times": {f"{k[0]}/{k[1]}": t for k, t in sk_times.items()}}, default=str))

    notes = []
    for res in results:
        for k, e in res["errors"].items():
            notes.append(f"- N = {res['units']}: {e}")
        mj = res.get("mujoco")
        if mj:
            notes.append(
                f"- N = {res['units']}, MuJoCo ({mj['steps_done']} of {mj['steps']} steps; the MJCF compiled in "
                f"{fmt_time(mj['load_s'])}, not timed): loop residual at the end {mj['loop_drift_final']:.1e} "
                f"(largest on the way {mj['loop_drift_max']:.1e}; rad and m, "
                f"{MEASURE[mj.get('drift_measure', 'screwkit')]}), "
                f"weld violation {mj['weld_violation_final']:.1e}, input {mj['final_input'][0]:.8f} rad for "
                f"{mj['target_final']:.8f} (lag {mj['input_lag']:.1e}); with screwkit's solved configuration as qpos "
                f"the sites sit {mj.get('static_site_deviation', float('nan')):.1e} m from screwkit's points "
                f"(the export itself)."
            )
        npr = res.get("numpy") or {}
        if "trajectory1000" in npr:
            tr = npr["trajectory1000"]
            notes.append(f"- N = {res['units']}, NumPy: {tr['newton_iterations']} Newton iterations over the 1001 "
                         f"instants; final conditioned residual {tr['residual']:.1e}; {npr['loop_terms']} loop terms; "
                         f"repetitions: mobility {npr['mobility']['reps']}, position {npr['position']['reps']}, "
                         f"trajectory {tr['reps']}.")
        if "selfcheck" in npr:
            notes.append(f"- N = {res['units']}, NumPy self-check: the scanned loop residuals equal sequential "
                         f"products to {npr['selfcheck']['loop_products']:.1e}; Jacobian = central differences; along q + t qd + t²/2 qdd the loops stay closed to second order ({npr['selfcheck']['acceleration_second_difference']:.1e}, {npr['selfcheck']['without_acceleration']:.1e} without qdd).")
    md = f"""# Peers in the same run: TSDAM ring

`benches/peers/run{' --quick' if a.quick else ''}` on {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')},
{machine()}; load average {load0:.2f} at the start, {load1:.2f} at the end; {elapsed / 60:.1f} min in all.
Code {v['commit']}, {v['rustc']}; Python {v['python']}, NumPy {v['numpy']}, SciPy {v['scipy']}, MuJoCo {v['mujoco']}.
Threads: {a.threads or 'default (all cores)'}.

{table}

- Sizes: `graphs/tsdam-ring.toml --param units=N`, 25 N joints (all revolute), 9 N + 1 loops, input `O#1`.
- Times: the peers' are the mean wall time of the computation (model loaded and compiled first;
  NumPy repeats `mobility` and `position` after a warm-up until 1 s has passed, at least 3 times,
  and times the trajectory once, after a warm-up run below 1,000 joints; the 5,000-joint
  mobility runs once); screwkit's are criterion's mean
  (`target/criterion/<task>/tsdam-ring/<N>/new/estimates.json`). Ratio > 1: screwkit is faster.
- Not quite the same work, in the peers' favour: screwkit's timed trajectory (`Trajectory::run`)
  also computes every body's and point's motion at every sample and polishes each Newton solve
  with one more step; NumPy computes the joints' q, q̇, q̈ and stops at the tolerance. Above 1M
  dense entries screwkit decides the rank by shift-invert subspace iteration on the sparse
  matrix; the NumPy peer always takes the full dense SVD.
- Agree: mobility equal to `screwkit mobility --json`; point positions within {TOLERANCE_M:g} m of
  `screwkit solve {GRAPH} --param units=N --set O#1=V --json` (V = {POSITION_VALUE} for position,
  {TRAJECTORY_TO} after the trajectory).
- MuJoCo steps the exported MJCF (soft welds close the loops, a position servo drives the input):
  it does not meet the loop equations exactly, so its drift and lag are reported beside it.

{chr(10).join(notes)}
"""
    md = md.rstrip() + "\n\n" + inverse_section(a, peer_env)
    if not a.no_structure:
        md = md.rstrip() + "\n\n" + structure_md()
    else:
        # Keep the frame models' section of the last run, and the sections after it, as they were.
        out = Path(a.out)
        previous = out.read_text() if out.exists() else ""
        if STRUCTURE_HEADING in previous:
            md = md.rstrip() + "\n\n" + previous[previous.index(STRUCTURE_HEADING):]
    Path(a.out).write_text(md)
    print(table)
    print(f"\n(written to {Path(a.out).relative_to(ROOT) if Path(a.out).is_relative_to(ROOT) else a.out}; "
          f"raw results in target/peers/results.json)")
    if notes:
        print("\n" + "\n".join(notes))


if __name__ == "__main__":
    main()
