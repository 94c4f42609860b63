//! `screwkit export`: the numeric model as JSON, for peer implementations and other tools, or
//! the mechanism as a MuJoCo MJCF model.

use crate::args::ExportArgs;
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use screwkit_graph::{JointKind, Topology};
use screwkit_kinematics::Kinematics;
use screwkit_structure::from_mechanism::LinkRole;
use screwkit_structure::opensees::{self, Labels, OpenSeesError};
use serde_json::{Value, json};

pub fn export(a: ExportArgs) -> Result<(), CliError> {
    if let Some(out) = &a.gltf {
        return gltf(&a, out);
    }
    if a.opensees {
        return emit(&opensees(&a)?, a.out.as_deref());
    }
    if !a.set.is_empty() || a.modes.is_some() {
        return Err(CliError::input(
            "--set and --modes describe the structure that --opensees writes",
            "add --opensees, or drop them: --json and --mjcf export the reference configuration",
        ));
    }
    let (source, m) = load(&a.graph)?;
    let topology = Topology::new(&m);
    let k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    let text = if a.mjcf {
        let anchors = m
            .joint_positions::<f64>(&m.param_values_f64())
            .map_err(|e| CliError::graph(e, Some(&source)))?;
        let kinds: Vec<JointKind> = m.joints.iter().map(|j| j.kind).collect();
        let mass = crate::dynamics::mass_model(&m, &source)?;
        screwkit_interop::mjcf_export::model_mjcf(&k, &kinds, &anchors, mass.as_ref())
    } else {
        let kinds: Vec<&str> = m.joints.iter().map(|j| j.kind.name()).collect();
        format!("{}\n", model_json(&k, &kinds))
    };
    emit(&text, a.out.as_deref())
}

/// The mechanism as binary glTF into `out`, with the motion of `--input …` as an animation.
fn gltf(a: &ExportArgs, out: &std::path::Path) -> Result<(), CliError> {
    use screwkit_api::simulate::{self, DURATION_HELP, VALUE_HELP, value};
    use screwkit_kinematics::model::body_poses;
    use screwkit_kinematics::{Trajectory, TrajectorySpec, bodies::Bodies};
    if !a.set.is_empty() || a.modes.is_some() || a.out.is_some() {
        return Err(CliError::input(
            "--set, --modes and --out do not go with --gltf",
            "--gltf names its own output file; drop the others",
        ));
    }
    let (source, m) = load(&a.graph)?;
    let topology = Topology::new(&m);
    let k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    let members = m
        .structure
        .as_ref()
        .map(|s| s.members.as_slice())
        .unwrap_or(&[]);
    let bodies = Bodies::new(&m, members).map_err(|e| kinematics_error(e, &source))?;
    let motion = match &a.input {
        None => None,
        Some(input) => {
            let text = |x: &Option<String>| x.clone().unwrap_or_default();
            let duration = value(&text(&a.duration), "--duration", DURATION_HELP)?;
            let steps = a.steps.unwrap_or(0);
            simulate::check_settings(steps, duration)?;
            let spec = TrajectorySpec {
                input: input.clone(),
                from: value(&text(&a.from), "--from", VALUE_HELP)?,
                to: value(&text(&a.to), "--to", VALUE_HELP)?,
                duration,
                steps,
                profile: simulate::profile(a.profile.as_deref().unwrap_or("quintic"))?,
            };
            let traj =
                Trajectory::new(&k, spec).map_err(|e| simulate::invalid(e, &source, input))?;
            let kin = traj.kinematics();
            let samples = traj
                .run(|_| {})
                .map_err(|e| CliError::compute(format!("{}: {e}", source.name)))?;
            Some(screwkit_interop::gltf::Motion {
                times: samples.iter().map(|s| s.t).collect(),
                poses: samples
                    .iter()
                    .map(|s| body_poses(&kin.model, &kin.geometry, &s.state.q))
                    .collect(),
            })
        }
    };
    let glb = screwkit_interop::gltf::model_glb(&m.name, &bodies, motion.as_ref())
        .map_err(|e| CliError::compute(format!("{}: {e}", source.name)))?;
    std::fs::write(out, glb).map_err(|e| {
        CliError::input(
            format!("cannot write `{}`: {e}", out.display()),
            "give --gltf a path in a directory that exists and that you may write to",
        )
    })
}

/// The text on stdout, or into `out`.
fn emit(text: &str, out: Option<&std::path::Path>) -> Result<(), CliError> {
    match out {
        None => {
            print!("{text}");
            Ok(())
        }
        Some(path) => std::fs::write(path, text).map_err(|e| {
            CliError::input(
                format!("cannot write `{}`: {e}", path.display()),
                "give --out a path in a directory that exists and that you may write to",
            )
        }),
    }
}

/// The structure `screwkit structure` analyses, as an OpenSeesPy script.
fn opensees(a: &ExportArgs) -> Result<String, CliError> {
    let (source, m, s) = crate::structure::analysed_structure(&a.graph, &a.set)?;
    let links = s
        .link_role
        .iter()
        .map(|r| match *r {
            LinkRole::Joint(j) => format!("joint {} ({})", s.joint_ids[j], m.joints[j].kind.name()),
            LinkRole::Rigid(b) => format!("rigid body {}", s.body_names[b]),
        })
        .collect();
    let labels = Labels {
        title: m.name.clone(),
        anchors: s
            .anchors
            .iter()
            .map(|(_, id, n)| (id.clone(), *n))
            .collect(),
        links,
    };
    opensees::script(&s.model, &labels, a.modes.unwrap_or(6)).map_err(|e| match e {
        OpenSeesError::Unaligned { .. } | OpenSeesError::Offset { .. } => {
            CliError::compute(format!(
                "{}: cannot be written for OpenSees exactly: {e}\n  fix it: latch that joint \
             (`latched = [...]` in [structure]) or orient the model so that the joint's axis is a \
             world axis x, y or z",
                source.name
            ))
        }
        OpenSeesError::Structure(e) => CliError::compute(format!("{}: {e}", source.name)),
    })
}

/// The model: the joints, freedoms with their reference screws, loops as signed factor lists in
/// product order, the spanning tree (each body's parent, the joint and the factors that carry the
/// parent to it),
/// points in the reference configuration and the inputs.
pub fn model_json(k: &Kinematics, joint_kinds: &[&str]) -> Value {
    let model = &k.model;
    let freedoms: Vec<Value> = model
        .freedoms
        .iter()
        .enumerate()
        .map(|(f, fr)| {
            let s = &k.geometry.screws[f];
            json!({
                "label": fr.label,
                "joint": model.joint_ids[fr.joint],
                "kind": joint_kinds[fr.joint],
                "screw": [s.w.x, s.w.y, s.w.z, s.v.x, s.v.y, s.v.z],
            })
        })
        .collect();
    let factors = |fs: &[screwkit_kinematics::model::Factor]| -> Vec<Value> {
        fs.iter()
            .map(|f| json!({"freedom": f.freedom, "sign": f.sign}))
            .collect()
    };
    let loops: Vec<Value> = model
        .loops
        .iter()
        .map(|l| Value::Array(factors(l)))
        .collect();
    let tree: Vec<Value> = model.tree_order[1..]
        .iter()
        .filter_map(|&b| {
            let (joint, parent) = model.parent[b]?;
            Some(json!({
                "body": model.body_names[b],
                "parent": model.body_names[parent],
                "joint": model.joint_ids[joint],
                "factors": factors(&model.crossing(joint, parent)),
            }))
        })
        .collect();
    let points: Vec<Value> = model
        .point_ids
        .iter()
        .zip(&model.point_body)
        .zip(&k.geometry.points)
        .map(|((id, &b), p)| json!({"id": id, "body": model.body_names[b], "position": [p.x, p.y, p.z]}))
        .collect();
    // Every joint, also those without a freedom (a `fixed` weld appears in no freedom's entry).
    let joints: Vec<Value> = model
        .joint_ids
        .iter()
        .zip(&model.joint_bodies)
        .zip(joint_kinds)
        .map(|((id, [a, b]), kind)| {
            json!({"id": id, "kind": kind, "bodies": [model.body_names[*a], model.body_names[*b]]})
        })
        .collect();
    json!({
        "mechanism": model.name,
        "convention": "screws are unit twists (w; v) in the world frame at the reference; a loop's product of exp(sign * q[freedom] * screw), in order, is the identity; a tree entry's factors carry its parent to the body",
        "ground": model.body_names[model.ground],
        "bodies": model.body_names,
        "joints": joints,
        "freedoms": freedoms,
        "loops": loops,
        "tree": tree,
        "points": points,
        "inputs": k.inputs.iter().map(|&f| model.freedoms[f].label.clone()).collect::<Vec<_>>(),
        "conditioning": {"center": [model.center.x, model.center.y, model.center.z], "length_scale": model.length_scale},
    })
}
