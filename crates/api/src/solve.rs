//! `solve`: input values from `J=V` text, the inputs chosen, one configuration with its motion,
//! and the JSON of `screwkit solve --json` (docs/solve-json.md).
//!
//! Owns the choice of inputs (`--input`, the file's `[input]`, the joints set), one value per
//! input, the messages about joints named by the user, and the JSON builders. Not: the solvers
//! (crates/kinematics), the text table the CLI prints.

use crate::Error;
use crate::load::kinematics_error;
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::mobility::DENSE_RANK_ENTRIES;
use screwkit_kinematics::model::KinematicModel;
use screwkit_kinematics::{Configuration, Kinematics, KinematicsError, MotionState, Sensitivity};
use serde_json::{Value, json};

/// Parse `J=V` where V is a number or an expression of numbers (`90deg`, `pi/2`).
pub fn assignment(text: &str, flag: &str) -> Result<(String, f64), Error> {
    let bad = |why: String| {
        Error::input(
            format!("`{flag} {text}`: {why}"),
            format!(
                "write it as `{flag} O2=90deg` or `{flag} O2=1.5708` (SI units or a deg suffix)"
            ),
        )
    };
    let (name, value) = text
        .split_once('=')
        .filter(|(n, v)| !n.trim().is_empty() && !v.trim().is_empty())
        .ok_or_else(|| bad("not of the form J=V".to_string()))?;
    let expr = screwkit_graph::expr::parse(value.trim()).map_err(|e| bad(e.message.clone()))?;
    let v = expr
        .eval::<f64>(&|_| None)
        .map_err(|e| bad(format!("{e} (values are numbers, not params)")))?;
    Ok((name.trim().to_string(), v))
}

/// The inputs: the joints named by `--input` if any, else the file's `[input]`, else the joints
/// named by `--set`.
pub fn choose_inputs(
    k: &mut Kinematics,
    input: &[String],
    sets: &[(String, f64)],
    source: &Source,
) -> Result<(), Error> {
    if !input.is_empty() {
        k.set_inputs(input)
            .map_err(|e| flag_error(e, &format!("--input {}", input.join(",")), source))?;
    } else if k.inputs.is_empty() {
        let labels: Vec<String> = sets.iter().map(|(n, _)| n.clone()).collect();
        k.set_inputs(&labels)
            .map_err(|e| flag_error(e, "--set", source))?;
    }
    Ok(())
}

/// An error about a joint named on the command line, with the flag that named it.
fn flag_error(e: KinematicsError, flag: &str, source: &Source) -> Error {
    match e {
        KinematicsError::BadInput(why) => Error::input(
            format!("{}: `{flag}`: {why}", source.name),
            "name joint freedoms of the file (`screwkit loops FILE` lists them); see --help",
        ),
        other => kinematics_error(other, source),
    }
}

/// One value per input from `J=V` assignments of `flag` (0 for the inputs not named).
pub fn per_input(
    k: &Kinematics,
    given: &[(String, f64)],
    flag: &str,
    source: &Source,
) -> Result<Vec<f64>, Error> {
    let mut out = vec![0.0; k.inputs.len()];
    for (name, v) in given {
        let f = k
            .freedom(name)
            .map_err(|e| flag_error(e, &format!("{flag} {name}=…"), source))?;
        let Some(i) = k.inputs.iter().position(|&x| x == f.index()) else {
            let inputs: Vec<&str> = k
                .inputs
                .iter()
                .map(|&f| k.model.freedoms[f].label.as_str())
                .collect();
            return Err(Error::input(
                format!(
                    "{}: `{flag} {name}=…`: `{name}` is not an input (inputs: {})",
                    source.name,
                    inputs.join(", ")
                ),
                "drive it by naming the inputs with --input, e.g. --input O2,O4",
            ));
        };
        out[i] = *v;
    }
    Ok(out)
}

/// The `--sensitivity` params, checked against the file before anything is solved (repeats
/// dropped).
pub fn sensitivity_params(
    asked: &[String],
    m: &Mechanism,
    source: &Source,
) -> Result<Vec<String>, Error> {
    let mut out: Vec<String> = Vec::new();
    for p in asked {
        let p = p.trim();
        if m.param(p).is_none() {
            return Err(Error::input(
                format!(
                    "{}: `--sensitivity {p}`: the file has no param `{p}`",
                    source.name
                ),
                format!(
                    "the params of this file are: {}",
                    screwkit_kinematics::sensitivity::param_names(m)
                ),
            ));
        }
        if !out.iter().any(|x| x == p) {
            out.push(p.to_string());
        }
    }
    Ok(out)
}

/// A sensitivity's error, with the params named as the user named them.
pub fn sensitivity_error(e: KinematicsError, source: &Source) -> Error {
    match e {
        KinematicsError::BadInput(why) => Error::input(
            format!("{}: {why}", source.name),
            "the mechanism moves only because of a special relation between its params (as \
             Bennett's condition); ask for a param whose dependents keep that relation through \
             the file's expressions",
        ),
        other => kinematics_error(other, source),
    }
}

/// A solved configuration: the position solve's result and the motion through it.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The solved joint values.
    pub config: Configuration,
    /// Velocities and accelerations at the configuration.
    pub state: MotionState,
}

/// The position from the reference to `sets` (one value per input, in `k.inputs` order), then
/// the velocities and accelerations for the input `rates` and `accels`.
pub fn solve(
    k: &Kinematics,
    sets: &[f64],
    rates: &[f64],
    accels: &[f64],
    source: &Source,
) -> Result<Solved, Error> {
    let config = k
        .position(&k.reference(), sets)
        .map_err(|e| kinematics_error(e, source))?;
    let state = k
        .motion(&config.q, rates, accels)
        .map_err(|e| kinematics_error(e, source))?;
    Ok(Solved { config, state })
}

/// The whole object `screwkit solve --json` prints: the state, the conditioning, and the
/// sensitivities when any were asked for.
pub fn solve_json(k: &Kinematics, solved: &Solved, sensitivities: &[Sensitivity]) -> Value {
    let config = &solved.config;
    let mut out = state_json(
        k,
        &solved.state,
        config.residual,
        config.iterations,
        config.steps,
    );
    if let Value::Object(o) = &mut out {
        o.insert("conditioning".to_string(), conditioning_json(k, config));
        if !sensitivities.is_empty() {
            o.insert(
                "sensitivities".to_string(),
                sensitivities_json(k, sensitivities),
            );
        }
    }
    out
}

/// How well the passive freedoms are determined where the solve ended (docs/solve-json.md):
/// the dense solve's own figures, else one dense SVD while that stays cheap (the size up to
/// which `mobility` decides ranks densely), else null.
pub fn conditioning_json(k: &Kinematics, config: &Configuration) -> Value {
    let rows = 6 * k.model.loops.len();
    let passive = k.model.freedom_count() - k.inputs.len();
    let c = config.conditioning.or_else(|| {
        (rows.saturating_mul(passive) <= DENSE_RANK_ENTRIES)
            .then(|| k.passive_conditioning(&config.q).ok())
            .flatten()
    });
    match c {
        Some(c) => json!({
            "passive_sigma_min": c.sigma_min,
            "passive_sigma_max": c.sigma_max,
            "ratio": c.ratio,
            "passive_rank": c.rank,
        }),
        None => Value::Null,
    }
}

/// The `sensitivity` object of `solve --json --sensitivity` (docs/solve-json.md).
pub fn sensitivities_json(k: &Kinematics, all: &[Sensitivity]) -> Value {
    let model = &k.model;
    let mut out = serde_json::Map::new();
    for s in all {
        let joints = joints_json(model, &s.q, &s.qd, &s.qdd);
        let mut points = serde_json::Map::new();
        for (i, id) in model.point_ids.iter().enumerate() {
            let p = &s.points[i];
            let mut entry = point_json(&p.position, &p.velocity, &p.acceleration);
            entry["speed"] = json!(p.speed);
            points.insert(id.clone(), entry);
        }
        out.insert(
            s.param.clone(),
            json!({"dependents": s.dependents, "joints": joints, "points": points}),
        );
    }
    Value::Object(out)
}

/// `{ID: {"q", "qd", "qdd"}}` for every freedom, as the contract's `joints` object.
fn joints_json(
    model: &KinematicModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> serde_json::Map<String, Value> {
    let mut joints = serde_json::Map::new();
    for (f, fr) in model.freedoms.iter().enumerate() {
        joints.insert(
            fr.label.clone(),
            json!({"q": q[f], "qd": qd[f], "qdd": qdd[f]}),
        );
    }
    joints
}

/// `{"position", "velocity", "acceleration"}` of one point.
fn point_json(
    p: &nalgebra::Vector3<f64>,
    v: &nalgebra::Vector3<f64>,
    a: &nalgebra::Vector3<f64>,
) -> Value {
    json!({"position": v3(p), "velocity": v3(v), "acceleration": v3(a)})
}

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// The state part of `solve --json`: convergence, inputs, joints, points and bodies.
pub fn state_json(
    k: &Kinematics,
    s: &MotionState,
    residual: f64,
    iterations: usize,
    steps: usize,
) -> Value {
    let model = &k.model;
    let joints = joints_json(model, &s.q, &s.qd, &s.qdd);
    let mut points = serde_json::Map::new();
    for (i, id) in model.point_ids.iter().enumerate() {
        let p = &s.points[i];
        points.insert(
            id.clone(),
            point_json(&p.position, &p.velocity, &p.acceleration),
        );
    }
    let mut bodies = serde_json::Map::new();
    for (b, name) in model.body_names.iter().enumerate() {
        let m = &s.bodies[b];
        let r = m.pose.rotation;
        bodies.insert(name.clone(), json!({
            "rotation": [[r[(0,0)], r[(0,1)], r[(0,2)]], [r[(1,0)], r[(1,1)], r[(1,2)]], [r[(2,0)], r[(2,1)], r[(2,2)]]],
            "translation": v3(&m.pose.translation),
            "angular_velocity": v3(&m.twist.w),
            "angular_acceleration": v3(&m.acceleration.w),
        }));
    }
    json!({
        "converged": true,
        "residual": residual,
        "iterations": iterations,
        "steps": steps,
        "inputs": k.inputs.iter().map(|&f| model.freedoms[f].label.clone()).collect::<Vec<_>>(),
        "idle_freedoms": s.info.idle,
        "joints": joints,
        "points": points,
        "bodies": bodies,
    })
}
