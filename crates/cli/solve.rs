//! `screwkit solve`: one configuration with its velocities and accelerations.

use crate::args::SolveArgs;
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use screwkit_api::solve::{SolveDocument, sensitivity_error, sensitivity_params};
pub use screwkit_api::solve::{assignment, choose_inputs, per_input};
use screwkit_graph::Topology;
use screwkit_kinematics::{Kinematics, MotionState, Sensitivity};

pub fn solve(a: SolveArgs) -> Result<(), CliError> {
    let (source, m) = load(&a.graph)?;
    let params = sensitivity_params(&a.sensitivity, &m, &source)?;
    // Mass properties are checked before anything is solved: a file without them is an input
    // error, whatever the kinematics would say.
    let inverse = a
        .dynamics
        .then(|| crate::dynamics::inverse_dynamics(&m, &source))
        .transpose()?;
    let topology = Topology::new(&m);
    let mut k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    k.branch = a.branch;
    let sets = a
        .set
        .iter()
        .map(|s| assignment(s, "--set"))
        .collect::<Result<Vec<_>, _>>()?;
    let rates = a
        .rate
        .iter()
        .map(|s| assignment(s, "--rate"))
        .collect::<Result<Vec<_>, _>>()?;
    let accels = a
        .accel
        .iter()
        .map(|s| assignment(s, "--accel"))
        .collect::<Result<Vec<_>, _>>()?;
    choose_inputs(&mut k, &a.input, &sets, &source)?;
    let targets = per_input(&k, &sets, "--set", &source)?;
    let input_rates = per_input(&k, &rates, "--rate", &source)?;
    let input_accels = per_input(&k, &accels, "--accel", &source)?;

    let solved = screwkit_api::solve::solve(&k, &targets, &input_rates, &input_accels, &source)?;
    let (config, state) = (&solved.config, &solved.state);
    let sensitivities = params
        .iter()
        .map(|p| {
            k.sensitivity(&m, state, p)
                .map_err(|e| sensitivity_error(e, &source))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let dynamics = (inverse.as_ref())
        .map(|inv| screwkit_api::dynamics::SolvedDynamics::at(&m, &k, inv, state, &source))
        .transpose()?;
    if a.json {
        let doc = SolveDocument::new(&k, &solved, &sensitivities, dynamics.as_ref());
        println!("{}", doc.to_value());
    } else {
        print!("{}", state_text(&k, state, config.residual, config.steps));
        for s in &sensitivities {
            print!("{}", sensitivity_text(&k, s));
        }
        if let Some(d) = &dynamics {
            print!(
                "{}",
                crate::dynamics::text(&k, &d.drive, &d.reactions, d.compliant.as_ref())
            );
        }
    }
    Ok(())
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
