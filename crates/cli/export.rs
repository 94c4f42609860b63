//! `screwkit export`: the numeric model as JSON, for peer implementations and other tools, or
//! the mechanism as a MuJoCo MJCF model.

use crate::args::ExportArgs;
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use screwkit_api::export;
use screwkit_graph::Topology;
use screwkit_kinematics::Kinematics;
use screwkit_structure::from_mechanism::LinkRole;
use screwkit_structure::opensees::{self, Labels, OpenSeesError};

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
        export::mjcf(&m, &k, &source)?
    } else {
        export::model_json(&m, &k)
    };
    emit(&text, a.out.as_deref())
}

/// The mechanism as binary glTF into `out`, with the motion of `--input …` as an animation.
fn gltf(a: &ExportArgs, out: &std::path::Path) -> Result<(), CliError> {
    if !a.set.is_empty() || a.modes.is_some() || a.out.is_some() {
        return Err(CliError::input(
            "--set, --modes and --out do not go with --gltf",
            "--gltf names its own output file; drop the others",
        ));
    }
    let (source, m) = load(&a.graph)?;
    let topology = Topology::new(&m);
    let k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    let text = |x: &Option<String>| x.clone().unwrap_or_default();
    let motion = a.input.as_ref().map(|input| export::MotionText {
        input: input.clone(),
        from: text(&a.from),
        to: text(&a.to),
        duration: text(&a.duration),
        steps: a.steps.unwrap_or(0),
        profile: a.profile.clone(),
    });
    let glb = export::gltf(&m, &k, &source, motion.as_ref())?;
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
