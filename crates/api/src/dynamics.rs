//! `--dynamics`: the mass properties of a file (its `[[body]]` tables, else its `[structure]`
//! members), and at a solved configuration the drive forces, energies and joint wrenches with
//! the JSON fields `solve --dynamics --json` adds (contract: `shared/design/dynamics.md`).
//!
//! Owns the choice of method for each joint's wrench (exact where determinate, else compliant
//! from the `[structure]`'s stiffness when the file has one, else minimum-norm) and the
//! messages of its failures, and the JSON fields and text table of `solve --dynamics`. Not:
//! the numerics (crates/kinematics' inverse dynamics, crates/structure's frame model).

use crate::Error;
use crate::solve::{ById, v3};
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::dynamics::{DriveState, DynamicsError, Reactions};
use screwkit_kinematics::{InverseDynamics, Kinematics, MassModel, MotionState};
use screwkit_structure::from_mechanism::BuildError;
use screwkit_structure::reactions::{CompliantReactions, compliant_reactions};
use serde::Serialize;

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

    /// The fields `solve --dynamics --json` adds.
    pub fn document<'a>(&'a self, k: &'a Kinematics) -> DynamicsDocument<'a> {
        DynamicsDocument::new(k, &self.drive, &self.reactions, self.compliant.as_ref())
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
/// `"tau"`, `"kinetic"`, `"potential"`, `"power"`, `"reactions"` and `"reactions_rank"`: the
/// fields `solve --dynamics --json` adds (shared/design/dynamics.md), and the dict of Python's
/// `Solution.dynamics`.
#[derive(Debug, Serialize)]
pub struct DynamicsDocument<'a> {
    /// The drive's generalised force by input (N·m for a rotation, N for a slide).
    tau: ById<'a, f64>,
    /// Kinetic energy (J).
    kinetic: f64,
    /// Potential energy −Σ m g·c (J).
    potential: f64,
    /// Drive power Σ τ·q̇ (W).
    power: f64,
    reactions: ById<'a, ReactionDocument>,
    reactions_rank: RankDocument<'a>,
}

/// One joint's wrench on its second body from its first (world frame, moment about `at`).
#[derive(Debug, Serialize)]
struct ReactionDocument {
    force: [f64; 3],
    moment: [f64; 3],
    determinate: bool,
    at: [f64; 3],
    /// `exact`, `compliant` or `minimum_norm`.
    method: &'static str,
    /// The rigid-body wrench, beside a compliant one.
    #[serde(skip_serializing_if = "Option::is_none")]
    minimum_norm: Option<WrenchDocument>,
}

/// A force (N) and a moment (N·m).
#[derive(Debug, Serialize)]
struct WrenchDocument {
    force: [f64; 3],
    moment: [f64; 3],
}

/// The rank decision behind the reactions, and the compliant solve's figures or failure.
#[derive(Debug, Serialize)]
struct RankDocument<'a> {
    rank: usize,
    states_of_self_stress: usize,
    tolerance: f64,
    smallest_kept_sigma: Option<f64>,
    largest_dropped_sigma: Option<f64>,
    residual: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    compliant: Option<CompliantDocument>,
    #[serde(skip_serializing_if = "Option::is_none")]
    compliant_error: Option<&'a str>,
}

/// The compliant solve: its residuals, its conditioning and the frame model's size.
#[derive(Debug, Serialize)]
struct CompliantDocument {
    residual: f64,
    release_residual: f64,
    smallest_relative_eigenvalue: f64,
    nodes: usize,
    elements: usize,
    links: usize,
}

impl<'a> DynamicsDocument<'a> {
    /// The document of the drive state, the rigid-body reactions and, when computed, the
    /// compliant ones (or why they could not be).
    pub fn new(
        k: &'a Kinematics,
        drive: &DriveState,
        reactions: &'a Reactions,
        compliant: Option<&'a Result<CompliantReactions, String>>,
    ) -> Self {
        let model = &k.model;
        let tau = k
            .inputs
            .iter()
            .zip(&drive.tau)
            .map(|(&f, &t)| (model.freedoms[f].label.as_str(), t))
            .collect();
        let solved = compliant.and_then(|c| c.as_ref().ok());
        let joints = reactions
            .joints
            .iter()
            .enumerate()
            .map(|(j, r)| {
                let by_stiffness = solved.filter(|_| !r.determinate).map(|c| &c.joints[j]);
                let doc = ReactionDocument {
                    force: v3(&by_stiffness.map_or(r.force, |c| c.force)),
                    moment: v3(&by_stiffness.map_or(r.moment, |c| c.moment)),
                    determinate: r.determinate,
                    at: v3(&r.point),
                    method: method(r.determinate, by_stiffness.is_some()),
                    minimum_norm: by_stiffness.map(|_| WrenchDocument {
                        force: v3(&r.force),
                        moment: v3(&r.moment),
                    }),
                };
                (r.joint.as_str(), doc)
            })
            .collect();
        let rank = RankDocument {
            rank: reactions.rank,
            states_of_self_stress: reactions.states,
            tolerance: reactions.tolerance,
            smallest_kept_sigma: reactions.smallest_kept,
            largest_dropped_sigma: reactions.largest_dropped,
            residual: reactions.residual,
            compliant: solved.map(|c| CompliantDocument {
                residual: c.residual,
                release_residual: c.release_residual,
                smallest_relative_eigenvalue: c.smallest_relative_eigenvalue,
                nodes: c.size[0],
                elements: c.size[1],
                links: c.size[2],
            }),
            compliant_error: compliant.and_then(|c| c.as_ref().err()).map(String::as_str),
        };
        DynamicsDocument {
            tau: ById(tau),
            kinetic: drive.kinetic,
            potential: drive.potential,
            power: drive.power,
            reactions: ById(joints),
            reactions_rank: rank,
        }
    }
}

/// The drive forces, energies and joint wrenches as the text `solve --dynamics` prints after
/// the kinematics.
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
