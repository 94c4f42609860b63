//! `--dynamics`: the mass properties of a file (its `[[body]]` tables, else its `[structure]`
//! members), and at a solved configuration the drive forces, energies and joint wrenches with
//! the JSON fields `solve --dynamics --json` adds (contract: `shared/design/dynamics.md`).
//!
//! Owns the choice of method for each joint's wrench (exact where determinate, else compliant
//! from the `[structure]`'s stiffness when the file has one, else minimum-norm) and the
//! messages of its failures. Not: the numerics (crates/kinematics' inverse dynamics,
//! crates/structure's frame model), the text table the CLI prints.

use crate::Error;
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
/// uniform members of its `[structure]` when it has that table. An input error when neither
/// gives any body a mass.
pub fn inverse_dynamics(m: &Mechanism, source: &Source) -> Result<InverseDynamics, Error> {
    let Some(mass) = mass_model(m, source)? else {
        return Err(Error::input(
            format!(
                "{}: --dynamics needs mass properties, and no body of this file has any",
                source.name
            ),
            NO_MASS_HELP,
        ));
    };
    InverseDynamics::with_mass(m, mass).map_err(|e| Error::graph(e, Some(source)))
}

/// The mass properties of `m` as [`inverse_dynamics`] takes them, or `None` when no body has
/// any (the MJCF export then writes its uniform kinematic masses).
pub fn mass_model(m: &Mechanism, source: &Source) -> Result<Option<MassModel<f64>>, Error> {
    let params = m.param_values_f64();
    let mut mass = MassModel::from_tables(m, &params).map_err(|e| Error::graph(e, Some(source)))?;
    if m.structure.is_some() {
        let derived = screwkit_structure::mass::member_mass(m).map_err(|e| match e {
            BuildError::Input(g) => Error::graph(g, Some(source)),
            other => Error::input(format!("{}: {other}", source.name), NO_MASS_HELP),
        })?;
        let tabled: Vec<usize> = m.dynamics.bodies.iter().map(|b| b.body.index()).collect();
        for (b, p) in derived.into_iter().enumerate() {
            if !tabled.contains(&b) {
                mass.bodies[b] = p;
            }
        }
    }
    Ok(mass.has_mass().then_some(mass))
}

/// A dynamics failure at a configuration: the joints cannot balance the bodies (a computation
/// that failed), or the velocity solve behind the drive forces failed.
pub fn dynamics_error(e: DynamicsError, source: &Source, at: &str) -> Error {
    match e {
        DynamicsError::Graph(g) => Error::graph(g, Some(source)),
        DynamicsError::Kinematics(k) if k.is_input_error() => Error::input(
            format!("{}: {at}: {k}", source.name),
            "the drive forces need inputs that fix the motion: see `screwkit mobility`",
        ),
        other => Error::compute(format!("{}: {at}: {other}", source.name)),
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

/// The inverse dynamics of one solved configuration: what `solve --dynamics` reports.
#[derive(Debug, Clone)]
pub struct SolvedDynamics {
    /// Drive forces, energies, power and the bodies' wrenches.
    pub drive: DriveState,
    /// The rigid-body joint wrenches (minimum-norm where not determinate).
    pub reactions: Reactions,
    /// The compliant ones, when the file has a `[structure]` and the mechanism is
    /// overconstrained here ([`compliant`]).
    pub compliant: Option<Result<CompliantReactions, String>>,
}

impl SolvedDynamics {
    /// The dynamics of `m` at `state` (a motion state of `k`) with the mass properties `inv`.
    pub fn at(
        m: &Mechanism,
        k: &Kinematics,
        inv: &InverseDynamics,
        state: &MotionState,
        source: &Source,
    ) -> Result<Self, Error> {
        let at = "at the solved configuration";
        let fail = |e| dynamics_error(e, source, at);
        let drive = inv.at(k, state).map_err(fail)?;
        let reactions = inv.reactions(k, state, &drive).map_err(fail)?;
        let compliant = compliant(m, k, inv, state, &drive, &reactions);
        Ok(Self {
            drive,
            reactions,
            compliant,
        })
    }

    /// The fields `solve --dynamics --json` adds ([`json_fields`]).
    pub fn json_fields(&self, k: &Kinematics) -> Vec<(String, Value)> {
        json_fields(k, &self.drive, &self.reactions, self.compliant.as_ref())
    }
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
