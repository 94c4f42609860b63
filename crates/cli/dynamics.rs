//! `--dynamics` of `simulate` and `solve`: the mass properties of a file (its `[[body]]`
//! tables, else its `[structure]` members), and the drive forces, energies and joint wrenches
//! as CSV columns and JSON fields (contract: `shared/design/dynamics.md`).

use crate::diagnostics::CliError;
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::dynamics::{DriveState, DynamicsError, Reactions};
use screwkit_kinematics::{InverseDynamics, Kinematics, MassModel, MotionState};
use screwkit_structure::from_mechanism::BuildError;
use screwkit_structure::reactions::{CompliantReactions, compliant_reactions};
use serde_json::{Value, json};

/// How to give a file mass properties, for the message when it has none.
pub const NO_MASS_HELP: &str = "add a [[body]] table for each body that has mass, e.g.\n  \
    [[body]]\n  id = \"crank\"\n  mass = 0.5                       # kg\n  \
    com = [\"a/2\", 0, 0]             # centre of mass, reference configuration (m)\n  \
    inertia = [1e-4, 1e-4, 2e-4, 0, 0, 0]   # Ixx Iyy Izz Ixy Ixz Iyz about the com (kg m²)\n  \
    and, for weight, [dynamics] gravity = [0, -9.80665, 0]; or a [structure] table, whose \
    members give every body a mass (docs/graph-format.md, \"Mass properties\"; \
    graphs/pendulum.toml is an example)";

/// The mass properties of `m`: its `[[body]]` tables, and for the bodies without one the
/// uniform members of its `[structure]` when it has that table. Exit 2 when neither gives any
/// body a mass.
pub fn inverse_dynamics(m: &Mechanism, source: &Source) -> Result<InverseDynamics, CliError> {
    let Some(mass) = mass_model(m, source)? else {
        return Err(CliError::input(
            format!(
                "{}: --dynamics needs mass properties, and no body of this file has any",
                source.name
            ),
            NO_MASS_HELP,
        ));
    };
    InverseDynamics::with_mass(m, mass).map_err(|e| CliError::graph(e, Some(source)))
}

/// The mass properties of `m` as [`inverse_dynamics`] takes them, or `None` when no body has
/// any (the MJCF export then writes its uniform kinematic masses).
pub fn mass_model(m: &Mechanism, source: &Source) -> Result<Option<MassModel<f64>>, CliError> {
    let params = m.param_values_f64();
    let mut mass =
        MassModel::from_tables(m, &params).map_err(|e| CliError::graph(e, Some(source)))?;
    if m.structure.is_some() {
        let derived = screwkit_structure::mass::member_mass(m).map_err(|e| match e {
            BuildError::Input(g) => CliError::graph(g, Some(source)),
            other => CliError::input(format!("{}: {other}", source.name), NO_MASS_HELP),
        })?;
        let tabled: Vec<usize> = m.dynamics.bodies.iter().map(|b| b.body).collect();
        for (b, p) in derived.into_iter().enumerate() {
            if !tabled.contains(&b) {
                mass.bodies[b] = p;
            }
        }
    }
    Ok(mass.has_mass().then_some(mass))
}

/// A dynamics failure at a configuration: the joints cannot balance the bodies (exit 1), or the
/// velocity solve behind the drive forces failed.
pub fn dynamics_error(e: DynamicsError, source: &Source, at: &str) -> CliError {
    match e {
        DynamicsError::Graph(g) => CliError::graph(g, Some(source)),
        DynamicsError::Kinematics(k) if k.is_input_error() => CliError::input(
            format!("{}: {at}: {k}", source.name),
            "the drive forces need inputs that fix the motion: see `screwkit mobility`",
        ),
        other => CliError::compute(format!("{}: {at}: {other}", source.name)),
    }
}

/// The compliant joint wrenches from the file's `[structure]` where they differ from the
/// rigid-body ones: `None` without a `[structure]` or without states of self-stress (every
/// joint determinate, the two agree); the message when the frame model cannot give them (a
/// loop of rigid bodies, an idle freedom the held inputs leave free), so that the minimum-norm
/// wrenches are still reported.
pub fn compliant(
    m: &Mechanism,
    k: &Kinematics,
    inv: &InverseDynamics,
    state: &MotionState,
    drive: &DriveState,
    reactions: &Reactions,
) -> Option<Result<CompliantReactions, String>> {
    (m.structure.is_some() && reactions.states > 0).then(|| {
        compliant_reactions(m, k, inv, state, drive, reactions).map_err(|e| match e {
            BuildError::Input(g) => g.message,
            other => other.to_string(),
        })
    })
}

/// How a joint's reported wrench was found (`"method"` in the JSON).
fn method(determinate: bool, compliant: bool) -> &'static str {
    match (determinate, compliant) {
        (true, _) => "exact",
        (false, true) => "compliant",
        (false, false) => "minimum_norm",
    }
}

/// `"tau"`, `"kinetic"`, `"potential"`, `"power"` and `"reactions"` for `solve --json`.
pub fn json_fields(
    k: &Kinematics,
    drive: &DriveState,
    reactions: &Reactions,
    compliant: Option<&Result<CompliantReactions, String>>,
) -> Vec<(String, Value)> {
    let model = &k.model;
    let mut tau = serde_json::Map::new();
    for (i, &f) in k.inputs.iter().enumerate() {
        tau.insert(model.freedoms[f].label.clone(), json!(drive.tau[i]));
    }
    let solved = compliant.and_then(|c| c.as_ref().ok());
    let v = |x: &nalgebra::Vector3<f64>| json!([x.x, x.y, x.z]);
    let mut joints = serde_json::Map::new();
    for (j, r) in reactions.joints.iter().enumerate() {
        let by_stiffness = solved.filter(|_| !r.determinate).map(|c| &c.joints[j]);
        let mut o = json!({
            "force": v(&by_stiffness.map_or(r.force, |c| c.force)),
            "moment": v(&by_stiffness.map_or(r.moment, |c| c.moment)),
            "determinate": r.determinate,
            "at": v(&r.point),
            "method": method(r.determinate, by_stiffness.is_some()),
        });
        if by_stiffness.is_some() {
            o["minimum_norm"] = json!({"force": v(&r.force), "moment": v(&r.moment)});
        }
        joints.insert(r.joint.clone(), o);
    }
    let mut rank = json!({
        "rank": reactions.rank,
        "states_of_self_stress": reactions.states,
        "tolerance": reactions.tolerance,
        "smallest_kept_sigma": reactions.smallest_kept,
        "largest_dropped_sigma": reactions.largest_dropped,
        "residual": reactions.residual,
    });
    match compliant {
        Some(Ok(c)) => {
            rank["compliant"] = json!({
                "residual": c.residual,
                "release_residual": c.release_residual,
                "smallest_relative_eigenvalue": c.smallest_relative_eigenvalue,
                "nodes": c.size[0],
                "elements": c.size[1],
                "links": c.size[2],
            });
        }
        Some(Err(e)) => rank["compliant_error"] = json!(e),
        None => {}
    }
    vec![
        ("tau".to_string(), Value::Object(tau)),
        ("kinetic".to_string(), json!(drive.kinetic)),
        ("potential".to_string(), json!(drive.potential)),
        ("power".to_string(), json!(drive.power)),
        ("reactions".to_string(), Value::Object(joints)),
        ("reactions_rank".to_string(), rank),
    ]
}

/// The same as text, after the kinematics of `solve`.
pub fn text(
    k: &Kinematics,
    drive: &DriveState,
    reactions: &Reactions,
    compliant: Option<&Result<CompliantReactions, String>>,
) -> String {
    let model = &k.model;
    let mut out = String::from("\ninput        tau (N·m or N)\n");
    for (i, &f) in k.inputs.iter().enumerate() {
        out.push_str(&format!(
            "{:<12} {:>14.8}\n",
            model.freedoms[f].label, drive.tau[i]
        ));
    }
    out.push_str(&format!(
        "kinetic energy {:.8} J, potential energy {:.8} J, drive power {:.8} W\n",
        drive.kinetic, drive.potential, drive.power
    ));
    out.push_str(
        "\njoint        force on its second body (N)            moment about its point (N·m)\n",
    );
    let f = |v: &nalgebra::Vector3<f64>| format!("({:>11.6}, {:>11.6}, {:>11.6})", v.x, v.y, v.z);
    let solved = compliant.and_then(|c| c.as_ref().ok());
    for (j, r) in reactions.joints.iter().enumerate() {
        let by_stiffness = solved.filter(|_| !r.determinate).map(|c| &c.joints[j]);
        out.push_str(&format!(
            "{:<12} {} {}{}\n",
            r.joint,
            f(&by_stiffness.map_or(r.force, |c| c.force)),
            f(&by_stiffness.map_or(r.moment, |c| c.moment)),
            match (r.determinate, by_stiffness.is_some()) {
                (true, _) => "",
                (false, true) => "  not determinate (compliant)",
                (false, false) => "  not determinate",
            }
        ));
    }
    if reactions.states > 0 {
        let s = if reactions.states == 1 { "" } else { "s" };
        let them = if reactions.states == 1 { "it" } else { "them" };
        out.push_str(&match compliant {
            Some(Ok(_)) => format!(
                "  {} state{s} of self-stress: the joints marked carry {them}, their wrenches are \
                 the compliant solution from the [structure]'s stiffness (inputs held); the \
                 minimum-norm rigid-body ones:\n",
                reactions.states
            ),
            _ => format!(
                "  {} state{s} of self-stress: the joints marked carry {them}, their wrenches are \
                 the minimum-norm solution of the rigid-body equations\n",
                reactions.states
            ),
        });
        if solved.is_some() {
            for r in reactions.joints.iter().filter(|r| !r.determinate) {
                out.push_str(&format!(
                    "  {:<10} {} {}\n",
                    r.joint,
                    f(&r.force),
                    f(&r.moment)
                ));
            }
        }
        if let Some(Err(e)) = compliant {
            out.push_str(&format!(
                "  (the [structure] gives no compliant solution here: {e})\n"
            ));
        }
    }
    out
}
