//! The TSDAM page's deployment-dynamics section: drive torque, energy and hinge forces of the
//! ring over three strokes, in space and in a 1 g ground test. Rendered from
//! [`DeploymentDynamics`] (computed by `screwkit_deployable::dynamics`); nothing is computed
//! here beyond picking and formatting.

use super::*;
use screwkit_deployable::dynamics::{DeploymentDynamics, LoadCase, MAIN_STROKE, StrokeDynamics};

/// What the template shows.
#[derive(Serialize)]
pub(super) struct DynamicsView {
    pub(super) intro: Vec<String>,
    pub(super) figures: Vec<Figure>,
    pub(super) summary: DataTable,
    pub(super) hinges: DataTable,
    pub(super) notes: Vec<String>,
}

/// `53 s`, `2 s`.
fn stroke_name(s: &StrokeDynamics) -> String {
    format!("{} s", sig(s.duration, 3))
}

fn file_stem(s: &StrokeDynamics) -> String {
    format!("torque-{}s.svg", sig(s.duration, 3))
}

/// The section, its figures and `dynamics.csv` into `files`.
pub(super) fn dynamics_view(
    d: &DeploymentDynamics,
    files: &mut ReportFiles,
) -> Result<DynamicsView, TsdamError> {
    files.insert("dynamics.csv", dynamics_csv(d));
    let mut figures = Vec::new();
    for s in &d.strokes {
        let name = file_stem(s);
        let mut c = LineChart::new(
            format!("Drive torque at O#1, the {} stroke", stroke_name(s)),
            "time t (s)",
            "drive torque τ (N·m)",
        );
        let pts = |c: &LoadCase| -> Vec<(f64, f64)> {
            s.times.iter().copied().zip(c.tau.iter().copied()).collect()
        };
        c.series
            .push(Series::new("space (no gravity)", pts(&s.space)).styled(0, 0));
        c.series
            .push(Series::new("1 g ground test, axis vertical", pts(&s.ground)).styled(1, 1));
        c.x_marker = Some((
            MAIN_STROKE * s.duration,
            format!("{}·T: end of the main stroke", sig(MAIN_STROKE, 2)),
        ));
        files.insert(&name, c.to_svg()?);
        figures.push(figure(
            &name,
            format!("Drive torque against time, {} stroke, space and 1 g", stroke_name(s)),
            format!(
                "The {} quintic stroke (12.54° → 80°), up to the last solved sample t = {} s. Space: peak |τ| {} N·m over the main stroke; 1 g: {} N·m. The rise at the end is the approach to the lock, where the torque is unbounded (see the text).",
                stroke_name(s),
                sig(s.space.last_tau.t, 4),
                sig(s.space.peak_tau.value.abs(), 4),
                sig(s.ground.peak_tau.value.abs(), 4),
            ),
        ));
    }
    figures.push(energy_figure(d, files)?);

    let summary = summary_table(d);
    let hinges = hinge_table(d);
    let first = &d.strokes[0];
    let intro = vec![
        "The paper gives no dynamics: every number in this section is ours, from the kinematic model above with masses we chose. It answers what the paper's 53 s deployment asks of its drive and its hinges, and what a faster stroke or a ground test would.".to_string(),
        format!(
            "Mass: every bar of the {n}-unit ring a uniform {section} of {mat} (ρ = {rho} kg/m³; the graph's default [structure]), {m} kg in all over {mb} bars; hubs, hinges, the mesh and the drive's own inertia are not in the model. Motion: the quintic drive of Sec. 3 (12.54° → 80°) over {strokes}, each stroke solved on its own at {steps} equal time steps; the drive torque is the generalised force at O#1 by virtual power over the mechanism's velocity space (docs/dynamics.md).",
            n = d.spec.units,
            section = d.section,
            mat = d.material,
            rho = sig(d.density, 4),
            m = sig(d.total_mass, 4),
            mb = d.massive_bodies,
            strokes = d.strokes.iter().map(stroke_name).collect::<Vec<_>>().join(", "),
            steps = d.spec.steps,
        ),
        format!(
            "Mount: the ring is held at the top hub between units 1 and 2 ({mount}), next to the drive's unit. Each hub keeps its attitude in the ring frame as the ring deploys, so the ring axis stays vertical through the stroke (largest tilt found: {tilt} rad): the 1 g case is a ground test with the axis vertical and the ring hanging from that hub without offloading, gravity {g} m/s² down the axis. The mount then carries the whole weight, {w} N at rest.",
            mount = d.spec.mount,
            tilt = sig(d.axis_tilt, 2),
            g = sig(d.spec.gravity, 6),
            w = sig(first.ground.mount_force.first().map_or(f64::NAN, |f| f[2]), 5),
        ),
    ];
    let notes = vec![
        format!(
            "The lock. At 80° the deployment freedom is lost (Sec. 3): the knees' speed per unit drive rate grows like 1/√(φd − φ), so the inertia the drive sees grows like 1/(φd − φ), and the quintic approaches with φd − φ ∝ (T − t)³ and a drive acceleration ∝ (T − t). The torque grows like (T − t)⁻² while the power stays finite: no finite drive torque takes the quintic exactly into the lock. The lock sample is not solved; the main-stroke peak (t ≤ {}·T) is the sizing figure, and the last solved sample (t = {}·T) shows the growth.",
            sig(MAIN_STROKE, 2),
            sig(first.fraction.last().copied().unwrap_or(f64::NAN), 3),
        ),
        "Scaling. In space the torque is all inertial, M(q) q̈ plus the velocity terms, both ∝ 1/T² at equal fractions of one profile: 53 s → 10 s multiplies it by 28.1, 53 s → 2 s by 702. In 1 g the weight adds dV/dq, the same at equal fractions whatever the stroke: it dominates the 53 s stroke and is lost in the 2 s one. crates/deployable/tests/dynamics.rs checks both on these computations, the gravity torque against dV/dq differenced from the potential of separately solved configurations, and the drive's work against the energy gained.".to_string(),
        format!(
            "Hinge forces. The ring is overconstrained ({} states of self-stress at every configuration sampled), so its rigid-body hinge forces are not unique: the ones given are the minimum-norm solution of the joint equilibrium (least Σ |m|² + L²|f|²), not what a ring with compliant joints would carry; {} of the {} hinges of the table are loaded by some state of self-stress. They are sampled every {} time steps and at the last solved sample. The mount's total force is determinate: the weight at rest, checked to roundoff.",
            d.self_stress_max,
            first.space.hinges.iter().filter(|h| !h.determinate).count(),
            first.space.hinges.len(),
            d.spec.reaction_every,
        ),
    ];
    Ok(DynamicsView {
        intro,
        figures,
        summary,
        hinges,
        notes,
    })
}

/// Kinetic energy, potential energy gained and the drive's work along the 53 s stroke.
fn energy_figure(d: &DeploymentDynamics, files: &mut ReportFiles) -> Result<Figure, TsdamError> {
    let s = &d.strokes[0];
    let mut c = LineChart::new(
        format!("Energy over the {} stroke", stroke_name(s)),
        "time t (s)",
        "energy (J)",
    );
    let series = |v: &[f64], from: f64| -> Vec<(f64, f64)> {
        s.times
            .iter()
            .copied()
            .zip(v.iter().map(|x| x - from))
            .collect()
    };
    let v0 = s.ground.potential.first().copied().unwrap_or(0.0);
    c.series
        .push(Series::new("drive work, 1 g", series(&s.ground.work, 0.0)).styled(1, 0));
    c.series
        .push(Series::new("potential gained, 1 g", series(&s.ground.potential, v0)).styled(2, 1));
    c.series
        .push(Series::new("drive work, space", series(&s.space.work, 0.0)).styled(0, 0));
    c.series
        .push(Series::new("kinetic", series(&s.space.kinetic, 0.0)).styled(3, 2));
    files.insert("dynamics-energy.svg", c.to_svg()?);
    let n = s.times.len() - 1;
    Ok(figure(
        "dynamics-energy.svg",
        format!("Energy against time, {} stroke", stroke_name(s)),
        format!(
            "The {} stroke: the ring's kinetic energy peaks at {} J (t = {} s; the same in both cases, the motion being the same); in 1 g the drive lifts the ring's centre of mass, {} J gained by the last solved sample, and its work ({} J) is that plus the kinetic energy left. In space the drive's work returns to the kinetic energy left ({} J): what it puts in while accelerating it takes back braking.",
            stroke_name(s),
            sig(s.space.peak_kinetic.value, 3),
            sig(s.space.peak_kinetic.t, 3),
            sig(s.ground.potential[n] - v0, 4),
            sig(s.ground.work[n], 4),
            sig(s.space.kinetic[n], 2),
        ),
    ))
}

fn summary_table(d: &DeploymentDynamics) -> DataTable {
    let mut rows = Vec::new();
    for s in &d.strokes {
        for (name, c) in [("space", &s.space), ("1 g", &s.ground)] {
            let n = c.work.len() - 1;
            let hinge = c.hinges.iter().max_by(|a, b| a.force.total_cmp(&b.force));
            let moment = c.hinges.iter().map(|h| h.moment).fold(0.0, f64::max);
            rows.push(vec![
                cell(stroke_name(s)),
                cell(name),
                num(format!(
                    "{} (t = {} s)",
                    sig(c.peak_tau.value, 4),
                    sig(c.peak_tau.t, 3)
                )),
                num(format!(
                    "{} (t = {} s)",
                    sig(c.last_tau.value, 4),
                    sig(c.last_tau.t, 4)
                )),
                num(sig(c.peak_kinetic.value, 4)),
                num(sig(c.peak_power.value.abs(), 4)),
                num(sig(c.work[n], 4)),
                num(hinge.map_or("—".into(), |h| {
                    format!("{} ({})", sig(h.force, 4), h.force_joint)
                })),
                num(sig(moment, 4)),
            ]);
        }
    }
    DataTable {
        caption: format!(
            "Drive and hinges by stroke (ours). τ is the torque the drive applies at O#1 about its axis (sign: the direction of q = 50° − 2φ, which decreases as the ring deploys); peak over t ≤ {}·T",
            sig(MAIN_STROKE, 2)
        ),
        head: vec![
            cell("stroke"),
            cell("case"),
            num("peak τ (N·m)"),
            num("τ at the last solved sample (N·m)"),
            num("peak kinetic energy (J)"),
            num("peak |power| (W)"),
            num("drive work (J)"),
            num("peak hinge |f| (N), where"),
            num("peak hinge |m| (N·m)"),
        ],
        rows,
    }
}

fn hinge_table(d: &DeploymentDynamics) -> DataTable {
    let mut head = vec![cell("hinge (every unit)")];
    for case in ["space", "1 g"] {
        for s in &d.strokes {
            head.push(num(format!("{}, {}", stroke_name(s), case)));
        }
    }
    let first = &d.strokes[0].space.hinges;
    let rows = (first.iter().enumerate())
        .map(|(i, h)| {
            let mut row = vec![classed(h.joint.clone(), "mono")];
            for space in [true, false] {
                for s in &d.strokes {
                    let c = if space { &s.space } else { &s.ground };
                    row.push(num(c
                        .hinges
                        .get(i)
                        .map_or("—".into(), |x| sig(x.force, 4))));
                }
            }
            row
        })
        .collect();
    DataTable {
        caption: "Peak hinge force |f| (N) over every unit and sampled instant: minimum-norm rigid-body solution of an overconstrained ring (not determinate)".into(),
        head,
        rows,
    }
}

fn dynamics_csv(d: &DeploymentDynamics) -> String {
    let mut out = String::from(
        "stroke_s,t,fraction,scissor_deg,q_rad,qd_rad_s,tau_space,tau_1g,kinetic,potential_1g,power_space,power_1g,work_space,work_1g\n",
    );
    for s in &d.strokes {
        for k in 0..s.times.len() {
            let row = [
                sig(s.duration, 4),
                fixed(s.times[k], 6),
                fixed(s.fraction[k], 6),
                sci(s.scissor_deg[k], 10),
                sci(s.q[k], 10),
                sci(s.qd[k], 10),
                sci(s.space.tau[k], 8),
                sci(s.ground.tau[k], 8),
                sci(s.space.kinetic[k], 8),
                sci(s.ground.potential[k], 8),
                sci(s.space.power[k], 8),
                sci(s.ground.power[k], 8),
                sci(s.space.work[k], 8),
                sci(s.ground.work[k], 8),
            ];
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}
