"""MuJoCo stepping the mechanism of `screwkit export FILE --mjcf`, its input driven along a motion.

The exported model's position actuators get ctrl = the input's target value at the end of each
step (the quintic from 0 to --to over --duration, --steps steps of duration/steps); everything
else is as exported: no gravity, no contacts, soft welds closing the loops, implicitfast. What is
timed: the --steps calls of mj_step (the model compiled and the data allocated before).

Reported, besides the time: how far the loops have drifted open (screwkit's loop residuals
evaluated at MuJoCo's qpos, through numpy_peer's model of the same `--json` export, when every
freedom is a MuJoCo joint; when the export closes revolute and spherical chords with `connect`s,
whose freedoms have no joint, MuJoCo's own equality violation at the sampled qpos; and MuJoCo's
own weld violations at the end), how far the input lags its target, and, when the run completes and `--solved` gives the output of
`screwkit solve FILE --set INPUT=TO --json`, the largest distance of a final site from the point
screwkit puts there. A static check goes with it: qpos set to screwkit's solved configuration,
the sites must sit on screwkit's points (a check of the export itself, independent of dynamics).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import mujoco
import numpy as np

import numpy_peer as npp


def joint_qpos(m, labels):
    """qpos address of the MuJoCo joint named after each freedom label."""
    return np.array([m.joint(lab).qposadr[0] for lab in labels], dtype=int)


def apply_couplings(m, d):
    """Set every equality-coupled joint (helical slides) from the joint it follows."""
    for i in range(m.neq):
        if m.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT and m.eq_obj2id[i] >= 0:
            c = m.eq_data[i]
            x = d.qpos[m.jnt_qposadr[m.eq_obj2id[i]]]
            d.qpos[m.jnt_qposadr[m.eq_obj1id[i]]] = c[0] + c[1] * x + c[2] * x**2 + c[3] * x**3 + c[4] * x**4


def weld_violation(m, d):
    """Largest |efc_pos| of the equality rows (position rows in m, rotation rows in rad)."""
    mujoco.mj_forward(m, d)
    rows = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return float(np.abs(d.efc_pos[: d.nefc][rows]).max()) if rows.any() else 0.0


def site_deviation(m, d, solved):
    return max(float(np.abs(d.site(pid).xpos - np.array(p["position"])).max()) for pid, p in solved["points"].items())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mjcf", help="the output of `screwkit export FILE --mjcf`")
    ap.add_argument("model", help="the output of `screwkit export FILE --json` (for the loop residuals)")
    ap.add_argument("--solved", help="the output of `screwkit solve FILE --set INPUT=TO --json`")
    ap.add_argument("--to", type=float, default=0.3)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--max-seconds", type=float, default=None,
                    help="stop stepping after this much wall time (the steps done are reported)")
    a = ap.parse_args(argv)

    ex = json.load(open(a.model))
    model = npp.Model(ex)
    t0 = time.perf_counter()
    m = mujoco.MjModel.from_xml_path(a.mjcf)
    d = mujoco.MjData(m)
    load_s = time.perf_counter() - t0
    m.opt.timestep = a.duration / a.steps
    # Freedoms of chords closed by `connect`s have no MuJoCo joint.
    present = [i for i, lab in enumerate(model.labels)
               if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, lab) >= 0]
    full = len(present) == len(model.labels)
    where = {i: k for k, i in enumerate(present)}
    labels = [model.labels[i] for i in present]
    adr = joint_qpos(m, labels)
    inputs = np.array([where[i] for i in model.inputs], dtype=int)
    assert m.nu == len(inputs), "one actuator per input"
    out = {"nbody": m.nbody, "njnt": m.njnt, "nv": m.nv, "neq": m.neq, "nsite": m.nsite, "nu": m.nu,
           "timestep": m.opt.timestep, "load_s": load_s, "mujoco": mujoco.__version__}

    solved = json.load(open(a.solved)) if a.solved else None
    if solved is not None:  # static check of the export: screwkit's configuration in MuJoCo
        for lab, i in zip(labels, adr):
            d.qpos[i] = solved["joints"][lab]["q"]
        apply_couplings(m, d)
        mujoco.mj_kinematics(m, d)
        out["static_site_deviation"] = site_deviation(m, d, solved)
        out["static_weld_violation"] = weld_violation(m, d)
        mujoco.mj_resetData(m, d)

    targets = np.array([npp.quintic((k + 1) * m.opt.timestep, a.duration, a.to)[0] for k in range(a.steps)])
    every = max(1, a.steps // 100)
    samples = []
    done = 0
    t0 = time.perf_counter()
    for k in range(a.steps):
        d.ctrl[:] = targets[k]
        mujoco.mj_step(m, d)
        done = k + 1
        if done % every == 0:
            samples.append(d.qpos[adr].copy())
            if a.max_seconds is not None and time.perf_counter() - t0 > a.max_seconds:
                break
    out["time_s"] = time.perf_counter() - t0
    out["steps"] = a.steps
    out["steps_done"] = done
    out["target_final"] = float(targets[done - 1])

    q = d.qpos[adr].copy()
    if full:
        drift = [float(np.abs(model.evaluate(qs)["r"]).max()) for qs in samples]
        final_drift = float(np.abs(model.evaluate(q)["r"]).max())  # raw: rad and m
    else:
        probe = mujoco.MjData(m)

        def violation(qs):
            probe.qpos[:] = d.qpos
            probe.qpos[adr] = qs
            return weld_violation(m, probe)

        drift = [violation(qs) for qs in samples]
        final_drift = violation(q)
    out["drift_measure"] = "screwkit" if full else "mujoco"
    out["final_input"] = q[inputs].tolist()
    out["input_lag"] = float(np.abs(q[inputs] - targets[done - 1]).max())
    out["loop_drift_final"] = final_drift
    out["loop_drift_max"] = max(drift) if drift else final_drift
    out["weld_violation_final"] = weld_violation(m, d)
    out["points"] = {pid: d.site(pid).xpos.tolist() for pid in model.point_ids}
    if solved is not None and done == a.steps:
        out["site_deviation"] = site_deviation(m, d, solved)
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
