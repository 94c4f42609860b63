//! `export`: the numeric model as the JSON document of `screwkit export --json` (for peer
//! implementations and other tools), the MuJoCo MJCF model of `--mjcf`, and the binary glTF of
//! `--gltf` with the motion of a driven input as its animation.
//!
//! Owns what each export contains and the messages of its failures. Not: the writers of the
//! formats (crates/interop), the OpenSees script (the structure that `screwkit structure`
//! analyses), where the bytes go (the CLI).

use crate::Error;
use crate::load::kinematics_error;
use crate::simulate::{self, DURATION_HELP, VALUE_HELP, value};
use crate::solve::v3;
use screwkit_graph::{BodyId, JointKind, Mechanism, Source};
use screwkit_kinematics::model::{Factor, KinematicModel, body_poses};
use screwkit_kinematics::{Kinematics, Trajectory, TrajectorySpec, bodies::Bodies};
use serde::Serialize;

/// How to read the screws, loops and tree of [`ModelDocument`]: written into the document.
pub const CONVENTION: &str = "screws are unit twists (w; v) in the world frame at the \
    reference; a loop's product of exp(sign * q[freedom] * screw), in order, is the identity; \
    a tree entry's factors carry its parent to the body";

/// The model `screwkit export --json` prints: the joints, freedoms with their reference screws,
/// loops as signed factor lists in product order, the spanning tree (each body's parent, the
/// joint and the factors that carry the parent to it), points in the reference configuration,
/// the inputs, and the solver's conditioning of the linear rows.
#[derive(Debug, Serialize)]
pub struct ModelDocument<'a> {
    mechanism: &'a str,
    convention: &'static str,
    ground: &'a str,
    bodies: &'a [String],
    /// Every joint, also those without a freedom (a `fixed` weld is in no freedom's entry).
    joints: Vec<JointDocument<'a>>,
    freedoms: Vec<FreedomDocument<'a>>,
    loops: Vec<Vec<FactorDocument>>,
    tree: Vec<TreeDocument<'a>>,
    points: Vec<PointDocument<'a>>,
    inputs: Vec<&'a str>,
    conditioning: ScaleDocument,
}

#[derive(Debug, Serialize)]
struct JointDocument<'a> {
    id: &'a str,
    kind: &'static str,
    bodies: [&'a str; 2],
}

#[derive(Debug, Serialize)]
struct FreedomDocument<'a> {
    label: &'a str,
    joint: &'a str,
    kind: &'static str,
    /// (w; v) at the reference, world frame.
    screw: [f64; 6],
}

/// One factor exp(sign · q[freedom] · screw) of a product.
#[derive(Debug, Serialize)]
struct FactorDocument {
    freedom: usize,
    sign: f64,
}

#[derive(Debug, Serialize)]
struct TreeDocument<'a> {
    body: &'a str,
    parent: &'a str,
    joint: &'a str,
    factors: Vec<FactorDocument>,
}

#[derive(Debug, Serialize)]
struct PointDocument<'a> {
    id: &'a str,
    body: &'a str,
    /// The reference position (m, ground frame).
    position: [f64; 3],
}

/// The centre and the length (m) that scale the linear rows of the closure.
#[derive(Debug, Serialize)]
struct ScaleDocument {
    center: [f64; 3],
    length_scale: f64,
}

fn factors(fs: &[Factor]) -> Vec<FactorDocument> {
    fs.iter()
        .map(|f| FactorDocument {
            freedom: f.freedom,
            sign: f.sign,
        })
        .collect()
}

impl<'a> ModelDocument<'a> {
    /// The model of `k`, whose joints (in file order) are of the kinds `joint_kinds`.
    pub fn new(k: &'a Kinematics, joint_kinds: &[JointKind]) -> Self {
        let model: &'a KinematicModel = &k.model;
        let name = |b: BodyId| model.body_names[b].as_str();
        let freedoms = model
            .freedoms
            .iter()
            .zip(&k.geometry.screws)
            .map(|(fr, s)| FreedomDocument {
                label: &fr.label,
                joint: &model.joint_ids[fr.joint],
                kind: joint_kinds[fr.joint].name(),
                screw: [s.w.x, s.w.y, s.w.z, s.v.x, s.v.y, s.v.z],
            })
            .collect();
        let tree = model.tree_order[1..]
            .iter()
            .filter_map(|&b| {
                let (joint, parent) = model.parent[b]?;
                Some(TreeDocument {
                    body: name(b),
                    parent: name(parent),
                    joint: &model.joint_ids[joint],
                    factors: factors(&model.crossing(joint, parent)),
                })
            })
            .collect();
        let points = model
            .point_ids
            .iter()
            .zip(&model.point_body)
            .zip(&k.geometry.points)
            .map(|((id, &b), p)| PointDocument {
                id,
                body: name(b),
                position: v3(p),
            })
            .collect();
        let joints = model
            .joint_ids
            .iter()
            .zip(&model.joint_bodies)
            .zip(joint_kinds)
            .map(|((id, &[a, b]), kind)| JointDocument {
                id,
                kind: kind.name(),
                bodies: [name(a), name(b)],
            })
            .collect();
        ModelDocument {
            mechanism: &model.name,
            convention: CONVENTION,
            ground: name(model.ground),
            bodies: &model.body_names,
            joints,
            freedoms,
            loops: model.loops.iter().map(|l| factors(l)).collect(),
            tree,
            points,
            inputs: k
                .inputs
                .iter()
                .map(|&f| model.freedoms[f].label.as_str())
                .collect(),
            conditioning: ScaleDocument {
                center: v3(&model.center),
                length_scale: model.length_scale,
            },
        }
    }

    /// As a JSON value.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a model document serialises")
    }
}

/// The joints' kinds, in file order.
fn kinds(m: &Mechanism) -> Vec<JointKind> {
    m.joints.iter().map(|j| j.kind).collect()
}

/// The text of `export --json`: the [`ModelDocument`] of `m` and a newline.
pub fn model_json(m: &Mechanism, k: &Kinematics) -> String {
    format!("{}\n", ModelDocument::new(k, &kinds(m)).to_value())
}

/// The MJCF model of `export --mjcf`: the file's mass properties when it has any
/// ([`crate::dynamics::mass_model`]), else uniform kinematic masses.
pub fn mjcf(m: &Mechanism, k: &Kinematics, source: &Source) -> Result<String, Error> {
    let anchors = m
        .joint_positions::<f64>(&m.param_values_f64())
        .map_err(|e| Error::graph(e, Some(source)))?;
    let mass = crate::dynamics::mass_model(m, source)?;
    Ok(screwkit_interop::model_mjcf(
        k,
        &kinds(m),
        &anchors,
        mass.as_ref(),
    ))
}

/// The driven motion of `export --gltf --input …`, as typed (the values are parsed as
/// `simulate`'s).
#[derive(Debug, Clone, Default)]
pub struct MotionText {
    /// The driven joint freedom.
    pub input: String,
    /// Its start value (a displacement from the reference).
    pub from: String,
    /// Its end value.
    pub to: String,
    /// The duration in seconds.
    pub duration: String,
    /// The number of time steps N (N + 1 samples).
    pub steps: usize,
    /// The motion profile; quintic when not given.
    pub profile: Option<String>,
}

impl MotionText {
    /// The trajectory it describes, its values checked as `simulate` checks them.
    pub fn spec(&self) -> Result<TrajectorySpec, Error> {
        let duration = value(&self.duration, "--duration", DURATION_HELP)?;
        simulate::check_settings(self.steps, duration)?;
        Ok(TrajectorySpec {
            input: self.input.clone(),
            from: value(&self.from, "--from", VALUE_HELP)?,
            to: value(&self.to, "--to", VALUE_HELP)?,
            duration,
            steps: self.steps,
            profile: simulate::profile(self.profile.as_deref().unwrap_or("quintic"))?,
        })
    }
}

/// The binary glTF of `export --gltf`: the bodies (shaped by the `[structure]`'s members when
/// the file has them) at the reference, and the motion of `motion`, when given, as an
/// animation (its values checked once the bodies are built).
pub fn gltf(
    m: &Mechanism,
    k: &Kinematics,
    source: &Source,
    motion: Option<&MotionText>,
) -> Result<Vec<u8>, Error> {
    let members = m
        .structure
        .as_ref()
        .map(|s| s.members.as_slice())
        .unwrap_or(&[]);
    let bodies = Bodies::new(m, members).map_err(|e| kinematics_error(e, source))?;
    let motion = match motion {
        None => None,
        Some(text) => {
            let traj = Trajectory::new(k, text.spec()?)
                .map_err(|e| simulate::invalid(e, source, &text.input))?;
            let kin = traj.kinematics();
            let samples = traj
                .run(|_| {})
                .map_err(|e| Error::compute(format!("{}: {e}", source.name)))?;
            Some(screwkit_interop::Motion {
                times: samples.iter().map(|s| s.t).collect(),
                poses: samples
                    .iter()
                    .map(|s| body_poses(&kin.model, &kin.geometry, &s.state.q))
                    .collect(),
            })
        }
    };
    screwkit_interop::model_glb(&m.name, &bodies, motion.as_ref())
        .map_err(|e| Error::compute(format!("{}: {e}", source.name)))
}
