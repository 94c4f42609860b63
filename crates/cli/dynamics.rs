//! `--dynamics` of `simulate` and `solve`: the mass properties, drive forces, energies and
//! joint wrenches are the library's (`screwkit_api::dynamics`, the same as Python's); here the
//! CLI's errors and the text `solve --dynamics` prints (contract: `shared/design/dynamics.md`).

use crate::diagnostics::CliError;
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::dynamics::{DriveState, DynamicsError, Reactions};
use screwkit_kinematics::{InverseDynamics, Kinematics, MassModel};
use screwkit_structure::reactions::CompliantReactions;

/// The mass properties of `m` ([`screwkit_api::dynamics::inverse_dynamics`]); exit 2 when no
/// body has any.
pub fn inverse_dynamics(m: &Mechanism, source: &Source) -> Result<InverseDynamics, CliError> {
    Ok(screwkit_api::dynamics::inverse_dynamics(m, source)?)
}

/// The mass properties of `m`, or `None` when no body has any
/// ([`screwkit_api::dynamics::mass_model`]).
pub fn mass_model(m: &Mechanism, source: &Source) -> Result<Option<MassModel<f64>>, CliError> {
    Ok(screwkit_api::dynamics::mass_model(m, source)?)
}

/// A dynamics failure at a configuration ([`screwkit_api::dynamics::dynamics_error`]).
pub fn dynamics_error(e: DynamicsError, source: &Source, at: &str) -> CliError {
    screwkit_api::dynamics::dynamics_error(e, source, at).into()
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
