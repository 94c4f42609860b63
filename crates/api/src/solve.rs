//! `solve`: input values from `J=V` text, the inputs chosen, one configuration with its motion,
//! and the JSON of `screwkit solve --json` (docs/solve-json.md).
//!
//! Owns the choice of inputs (`--input`, the file's `[input]`, the joints set), one value per
//! input, the messages about joints named by the user, the JSON document and the text tables.
//! Not: the solvers (crates/kinematics).

use crate::Error;
use crate::dynamics::{DynamicsDocument, SolvedDynamics};
use crate::load::kinematics_error;
use nalgebra::Vector3;
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::Conditioning;
use screwkit_kinematics::mobility::DENSE_RANK_ENTRIES;
use screwkit_kinematics::model::KinematicModel;
use screwkit_kinematics::{Configuration, Kinematics, KinematicsError, MotionState, Sensitivity};
use serde::Serialize;
use serde_json::Value;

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
        let Some(i) = k.inputs.iter().position(|&x| x == f) else {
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
                    screwkit_kinematics::param_names(m)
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

/// The whole object `screwkit solve --json` prints (docs/solve-json.md): the state, the
/// conditioning, the sensitivities when any were asked for, and with `--dynamics` the fields
/// of [`DynamicsDocument`]. Fields in the contract's order.
#[derive(Debug, Serialize)]
pub struct SolveDocument<'a> {
    #[serde(flatten)]
    state: StateDocument<'a>,
    /// `null` when neither the solve nor one cheap dense SVD gave it.
    conditioning: Option<ConditioningDocument>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensitivities: Option<ById<'a, SensitivityDocument<'a>>>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    dynamics: Option<DynamicsDocument<'a>>,
}

impl<'a> SolveDocument<'a> {
    /// The document of `solved` (a solve of `k`), its sensitivities and, if computed, its
    /// inverse dynamics.
    pub fn new(
        k: &'a Kinematics,
        solved: &'a Solved,
        sensitivities: &'a [Sensitivity],
        dynamics: Option<&'a SolvedDynamics>,
    ) -> Self {
        let config = &solved.config;
        SolveDocument {
            state: StateDocument::new(
                k,
                &solved.state,
                config.residual,
                config.iterations,
                config.steps,
            ),
            conditioning: conditioning(k, config).map(|c| ConditioningDocument {
                passive_sigma_min: c.sigma_min,
                passive_sigma_max: c.sigma_max,
                ratio: c.ratio,
                passive_rank: c.rank,
            }),
            sensitivities: (!sensitivities.is_empty())
                .then(|| sensitivity_documents(k, sensitivities)),
            dynamics: dynamics.map(|d| d.document(k)),
        }
    }

    /// As a JSON value.
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("a solve document serialises")
    }
}

/// How well the passive freedoms are determined where the solve ended (docs/solve-json.md):
/// the dense solve's own figures, else one dense SVD while that stays cheap (the size up to
/// which `mobility` decides ranks densely), else none.
pub fn conditioning(k: &Kinematics, config: &Configuration) -> Option<Conditioning> {
    let rows = 6 * k.model.loops.len();
    let passive = k.model.freedom_count() - k.inputs.len();
    config.conditioning.or_else(|| {
        (rows.saturating_mul(passive) <= DENSE_RANK_ENTRIES)
            .then(|| k.passive_conditioning(&config.q).ok())
            .flatten()
    })
}

/// The `conditioning` object: the passive Jacobian's kept singular values.
#[derive(Debug, Serialize)]
struct ConditioningDocument {
    passive_sigma_min: f64,
    passive_sigma_max: f64,
    ratio: f64,
    passive_rank: usize,
}

/// The `sensitivities` object of `solve --json --sensitivity`, by param (docs/solve-json.md).
pub fn sensitivity_documents<'a>(
    k: &'a Kinematics,
    all: &'a [Sensitivity],
) -> ById<'a, SensitivityDocument<'a>> {
    let model = &k.model;
    ById(
        all.iter()
            .map(|s| {
                let points = model
                    .point_ids
                    .iter()
                    .zip(&s.points)
                    .map(|(id, p)| {
                        let motion = PointDocument::new(&p.position, &p.velocity, &p.acceleration);
                        let speed = p.speed;
                        (id.as_str(), SensitivityPointDocument { motion, speed })
                    })
                    .collect();
                let doc = SensitivityDocument {
                    dependents: &s.dependents,
                    joints: joints(model, &s.q, &s.qd, &s.qdd),
                    points: ById(points),
                };
                (s.param.as_str(), doc)
            })
            .collect(),
    )
}

/// The derivatives with respect to one param: `{"dependents", "joints", "points"}`.
#[derive(Debug, Serialize)]
pub struct SensitivityDocument<'a> {
    /// The param and the params that follow it through their expressions.
    dependents: &'a [String],
    joints: ById<'a, JointDocument>,
    points: ById<'a, SensitivityPointDocument>,
}

/// A point's derivatives, and the derivative of its speed (`null` at a kink, at rest).
#[derive(Debug, Serialize)]
struct SensitivityPointDocument {
    #[serde(flatten)]
    motion: PointDocument,
    speed: Option<f64>,
}

/// A JSON object whose keys are ids, in the model's order.
#[derive(Debug)]
pub struct ById<'a, T>(pub(crate) Vec<(&'a str, T)>);

impl<T: Serialize> Serialize for ById<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (*k, v)))
    }
}

/// `{"q", "qd", "qdd"}` of one freedom.
#[derive(Debug, Serialize)]
pub(crate) struct JointDocument {
    q: f64,
    qd: f64,
    qdd: f64,
}

/// `{ID: {"q", "qd", "qdd"}}` for every freedom, as the contract's `joints` object.
fn joints<'a>(
    model: &'a KinematicModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> ById<'a, JointDocument> {
    ById(
        model
            .freedoms
            .iter()
            .enumerate()
            .map(|(f, fr)| {
                let doc = JointDocument {
                    q: q[f],
                    qd: qd[f],
                    qdd: qdd[f],
                };
                (fr.label.as_str(), doc)
            })
            .collect(),
    )
}

/// `{"position", "velocity", "acceleration"}` of one point (m, m/s, m/s², ground frame).
#[derive(Debug, Serialize)]
pub(crate) struct PointDocument {
    position: [f64; 3],
    velocity: [f64; 3],
    acceleration: [f64; 3],
}

impl PointDocument {
    fn new(p: &Vector3<f64>, v: &Vector3<f64>, a: &Vector3<f64>) -> Self {
        PointDocument {
            position: v3(p),
            velocity: v3(v),
            acceleration: v3(a),
        }
    }
}

/// A vector as the JSON array `[x, y, z]`.
pub(crate) fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A body's pose and motion, ground frame.
#[derive(Debug, Serialize)]
struct BodyDocument {
    /// Row-major.
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
    angular_velocity: [f64; 3],
    angular_acceleration: [f64; 3],
}

/// The state part of `solve --json`: convergence, inputs, joints, points and bodies.
#[derive(Debug, Serialize)]
pub struct StateDocument<'a> {
    /// Always `true`: a solve that does not converge is an error, not a document.
    converged: bool,
    residual: f64,
    iterations: usize,
    steps: usize,
    inputs: Vec<&'a str>,
    idle_freedoms: usize,
    joints: ById<'a, JointDocument>,
    points: ById<'a, PointDocument>,
    bodies: ById<'a, BodyDocument>,
}

impl<'a> StateDocument<'a> {
    /// The state `s` of `k` reached with closure `residual` after `iterations` Newton
    /// iterations of the last of `steps` continuation steps.
    pub fn new(
        k: &'a Kinematics,
        s: &MotionState,
        residual: f64,
        iterations: usize,
        steps: usize,
    ) -> Self {
        let model = &k.model;
        let points = model
            .point_ids
            .iter()
            .zip(&s.points)
            .map(|(id, p)| {
                let doc = PointDocument::new(&p.position, &p.velocity, &p.acceleration);
                (id.as_str(), doc)
            })
            .collect();
        let bodies = model
            .body_names
            .iter()
            .zip(&s.bodies)
            .map(|(name, m)| {
                let r = m.pose.rotation;
                let row = |i: usize| [r[(i, 0)], r[(i, 1)], r[(i, 2)]];
                let doc = BodyDocument {
                    rotation: [row(0), row(1), row(2)],
                    translation: v3(&m.pose.translation),
                    angular_velocity: v3(&m.twist.w),
                    angular_acceleration: v3(&m.acceleration.w),
                };
                (name.as_str(), doc)
            })
            .collect();
        StateDocument {
            converged: true,
            residual,
            iterations,
            steps,
            inputs: k
                .inputs
                .iter()
                .map(|&f| model.freedoms[f].label.as_str())
                .collect(),
            idle_freedoms: s.info.idle,
            joints: joints(model, &s.q, &s.qd, &s.qdd),
            points: ById(points),
            bodies: ById(bodies),
        }
    }
}

/// The text `screwkit solve` prints: the state's table, each sensitivity's, and with
/// `--dynamics` the drive forces and joint wrenches ([`crate::dynamics::text`]).
pub fn solve_text(
    k: &Kinematics,
    solved: &Solved,
    sensitivities: &[Sensitivity],
    dynamics: Option<&SolvedDynamics>,
) -> String {
    let config = &solved.config;
    let mut out = state_text(k, &solved.state, config.residual, config.steps);
    for s in sensitivities {
        out.push_str(&sensitivity_text(k, s));
    }
    if let Some(d) = dynamics {
        out.push_str(&crate::dynamics::text(
            k,
            &d.drive,
            &d.reactions,
            d.compliant.as_ref(),
        ));
    }
    out
}

fn sensitivity_text(k: &Kinematics, s: &Sensitivity) -> String {
    let model = &k.model;
    let p = &s.param;
    let mut out = format!("\nsensitivity to {p} (exact, inputs held)");
    if !s.enters_geometry {
        out.push_str(": it does not enter the geometry, every derivative is 0\n");
        return out;
    }
    if s.dependents.len() > 1 {
        out.push_str(&format!(", through {}", s.dependents[1..].join(", ")));
    }
    out.push('\n');
    let head = |what: &str| format!("{what}/d{p}");
    out.push_str(&format!(
        "{:<12} {:>14} {:>14} {:>14}\n",
        "joint",
        head("dq"),
        head("dqd"),
        head("dqdd")
    ));
    for (f, fr) in model.freedoms.iter().enumerate() {
        out.push_str(&format!(
            "{:<12} {:>14.8} {:>14.8} {:>14.8}\n",
            fr.label, s.q[f], s.qd[f], s.qdd[f]
        ));
    }
    if !model.point_ids.is_empty() {
        out.push_str(&format!(
            "{:<12} {:<36} {:<36} {:<36} {}\n",
            "point",
            head("d position"),
            head("d velocity"),
            head("d acceleration"),
            head("d|v|")
        ));
        let f =
            |v: &nalgebra::Vector3<f64>| format!("({:>10.6}, {:>10.6}, {:>10.6})", v.x, v.y, v.z);
        for (i, id) in model.point_ids.iter().enumerate() {
            let q = &s.points[i];
            let speed = q
                .speed
                .map_or("kink (at rest)".to_string(), |x| format!("{x:.6}"));
            out.push_str(&format!(
                "{:<12} {} {} {} {}\n",
                id,
                f(&q.position),
                f(&q.velocity),
                f(&q.acceleration),
                speed
            ));
        }
    }
    out
}

fn state_text(k: &Kinematics, s: &MotionState, residual: f64, steps: usize) -> String {
    let model = &k.model;
    let mut out = format!(
        "{}: converged in {steps} continuation step{}, closure residual {residual:.1e}\n",
        model.name,
        if steps == 1 { "" } else { "s" }
    );
    if s.info.idle > 0 {
        out.push_str(&format!(
            "  {} idle freedom(s) held still (their rates are set to 0)\n",
            s.info.idle
        ));
    }
    out.push_str("\njoint          q              qd             qdd\n");
    for (f, fr) in model.freedoms.iter().enumerate() {
        out.push_str(&format!(
            "{:<12} {:>14.8} {:>14.8} {:>14.8}\n",
            fr.label, s.q[f], s.qd[f], s.qdd[f]
        ));
    }
    if !model.point_ids.is_empty() {
        out.push_str("\npoint        position (m)                            velocity (m/s)                          acceleration (m/s²)\n");
        for (i, id) in model.point_ids.iter().enumerate() {
            let p = &s.points[i];
            let f = |v: &nalgebra::Vector3<f64>| {
                format!("({:>10.6}, {:>10.6}, {:>10.6})", v.x, v.y, v.z)
            };
            out.push_str(&format!(
                "{:<12} {} {} {}\n",
                id,
                f(&p.position),
                f(&p.velocity),
                f(&p.acceleration)
            ));
        }
    }
    out
}
