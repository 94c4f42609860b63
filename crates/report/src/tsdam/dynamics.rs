//! The TSDAM page's deployment-dynamics section: drive torque, energy and hinge forces of the
//! ring over three strokes, in space and in a 1 g ground test. Rendered from
//! [`DeploymentDynamics`] (computed by `screwkit_deployable::dynamics`); nothing is computed
//! here beyond picking and formatting.

use super::*;
use screwkit_deployable::dynamics::{
    DeploymentDynamics, HingePeak, LoadCase, MAIN_STROKE, StrokeDynamics,
};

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
    figures.push(hinge_figure(d, files)?);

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
    let top = |hs: &[HingePeak]| hs.iter().map(|h| h.force).fold(0.0, f64::max);
    let ratios = (d.strokes.iter())
        .flat_map(|s| [&s.space, &s.ground])
        .map(|c| top(&c.compliant_hinges) / top(&c.hinges))
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        });
    let notes = vec![
        format!(
            "The lock. At 80° the deployment freedom is lost (Sec. 3): the knees' speed per unit drive rate grows like 1/√(φd − φ), so the inertia the drive sees grows like 1/(φd − φ), and the quintic approaches with φd − φ ∝ (T − t)³ and a drive acceleration ∝ (T − t). The torque grows like (T − t)⁻² while the power stays finite: no finite drive torque takes the quintic exactly into the lock. The lock sample is not solved; the main-stroke peak (t ≤ {}·T) is the sizing figure, and the last solved sample (t = {}·T) shows the growth.",
            sig(MAIN_STROKE, 2),
            sig(first.fraction.last().copied().unwrap_or(f64::NAN), 3),
        ),
        "Scaling. In space the torque is all inertial, M(q) q̈ plus the velocity terms, both ∝ 1/T² at equal fractions of one profile: 53 s → 10 s multiplies it by 28.1, 53 s → 2 s by 702. In 1 g the weight adds dV/dq, the same at equal fractions whatever the stroke: it dominates the 53 s stroke and is lost in the 2 s one. crates/deployable/tests/dynamics.rs checks both on these computations, the gravity torque against dV/dq differenced from the potential of separately solved configurations, and the drive's work against the energy gained.".to_string(),
        format!(
            "Hinge forces. The ring is overconstrained ({} states of self-stress at every configuration sampled), so its rigid-body hinge forces are not unique: {} of the {} hinges of the table are loaded by some state of self-stress. Two solutions are given. Compliant (what a ring of these bars carries, within this model): from the stiffness of the ring's bars, the same {} bars of {} whose masses drive the motion — at each sampled configuration the ring becomes a frame of Timoshenko beams ({} nodes, {} elements, {} hinge links releasing each hinge's rotation), the drive held at O#1 and the mount {} clamped, each bar loaded with its d'Alembert wrench (inertia and weight) at its anchor nearest its centre of mass; one static solve, the hinge wrenches read from the links. The hinges themselves and the hubs are rigid: the bars' elasticity (axial, bending, shear, torsion) is the only compliance. Minimum-norm: the least Σ |m|² + L²|f|² among the rigid-body solutions, what no physical ring chooses, shown for comparison. Both balance every bar (checked in crates/deployable/tests/dynamics.rs against the Newton–Euler wrenches to 1e-6 of the load; the mount's resultant is determinate and the same in both). The stiffness follows the configuration, so each sampled configuration has its own factorisation ({} in all), shared by the six load cases through it. Sampled every {} time steps and at the last solved sample; the same tests solve every sample and check that these peaks are within 2 % of theirs. In space the compliant hinge forces, like the torque, scale as 1/T² at equal fractions. The compliant peaks are {} to {} times the minimum-norm ones: the minimum norm spreads the load as evenly as equilibrium allows, by construction, and the bars' stiffness does not.",
            d.self_stress_max,
            first.space.hinges.iter().filter(|h| !h.determinate).count(),
            first.space.hinges.len(),
            d.section,
            d.material,
            d.compliant.size[0],
            d.compliant.size[1],
            d.compliant.size[2],
            d.spec.mount,
            d.compliant.factorisations,
            d.spec.reaction_every,
            sig(ratios.0, 3),
            sig(ratios.1, 3),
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

/// The largest hinge force over the ring at each sampled instant of the 53 s stroke, both
/// methods, both cases.
fn hinge_figure(d: &DeploymentDynamics, files: &mut ReportFiles) -> Result<Figure, TsdamError> {
    let s = &d.strokes[0];
    let name = format!("hinge-force-{}s.svg", sig(s.duration, 3));
    let mut c = LineChart::new(
        format!(
            "Largest hinge force in the ring, the {} stroke",
            stroke_name(s)
        ),
        "time t (s)",
        "largest hinge |f| (N)",
    );
    let pts = |v: &[f64]| -> Vec<(f64, f64)> {
        (s.reaction_samples.iter().map(|&i| s.times[i]))
            .zip(v.iter().copied())
            .collect()
    };
    c.series
        .push(Series::new("1 g, compliant", pts(&s.ground.largest_compliant_force)).styled(1, 0));
    c.series
        .push(Series::new("1 g, minimum-norm", pts(&s.ground.largest_force)).styled(1, 1));
    c.series
        .push(Series::new("space, compliant", pts(&s.space.largest_compliant_force)).styled(0, 0));
    c.series
        .push(Series::new("space, minimum-norm", pts(&s.space.largest_force)).styled(0, 1));
    files.insert(&name, c.to_svg()?);
    let top = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    Ok(figure(
        &name,
        format!(
            "Largest hinge force against time, {} stroke, compliant and minimum-norm",
            stroke_name(s)
        ),
        format!(
            "The largest |f| over the ring's {} hinges at each sampled instant of the {} stroke (every {} time steps and the last solved sample). Compliant, from the stiffness of the ring's bars: peak {} N in 1 g, {} N in space; the minimum-norm rigid-body solution: {} N and {} N. The bars need the same wrenches either way; the two methods split them differently among the overconstrained hinges.",
            s.space.hinges.len() * d.spec.units,
            stroke_name(s),
            d.spec.reaction_every,
            sig(top(&s.ground.largest_compliant_force), 4),
            sig(top(&s.space.largest_compliant_force), 4),
            sig(top(&s.ground.largest_force), 4),
            sig(top(&s.space.largest_force), 4),
        ),
    ))
}

fn summary_table(d: &DeploymentDynamics) -> DataTable {
    let mut rows = Vec::new();
    for s in &d.strokes {
        for (name, c) in [("space", &s.space), ("1 g", &s.ground)] {
            let n = c.work.len() - 1;
            let peak = |hs: &[HingePeak]| -> (String, String) {
                let h = hs.iter().max_by(|a, b| a.force.total_cmp(&b.force));
                let moment = hs.iter().map(|h| h.moment).fold(0.0, f64::max);
                (
                    h.map_or("—".into(), |h| {
                        format!(
                            "{} ({}, t = {} s)",
                            sig(h.force, 4),
                            h.force_joint,
                            sig(h.force_t, 4)
                        )
                    }),
                    sig(moment, 4),
                )
            };
            let (f_min, m_min) = peak(&c.hinges);
            let (f_compliant, m_compliant) = peak(&c.compliant_hinges);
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
                num(f_compliant),
                num(m_compliant),
                num(f_min),
                num(m_min),
            ]);
        }
    }
    DataTable {
        caption: format!(
            "Drive and hinges by stroke (ours). τ is the torque the drive applies at O#1 about its axis (sign: the direction of q = 50° − 2φ, which decreases as the ring deploys); peak over t ≤ {}·T. Hinge forces: the largest over every hinge of the ring and every sampled instant (every {} time steps and the last solved one), by two methods: compliant, from the stiffness of the ring's bars (the frame model of its [structure], drive held, mount clamped); minimum-norm, the least-norm rigid-body solution. Both balance every bar",
            sig(MAIN_STROKE, 2),
            d.spec.reaction_every
        ),
        head: vec![
            cell("stroke"),
            cell("case"),
            num("peak τ (N·m)"),
            num("τ at the last solved sample (N·m)"),
            num("peak kinetic energy (J)"),
            num("peak |power| (W)"),
            num("drive work (J)"),
            num("peak hinge |f| (N), compliant: where, when"),
            num("peak hinge |m| (N·m), compliant"),
            num("peak hinge |f| (N), minimum-norm: where, when"),
            num("peak hinge |m| (N·m), minimum-norm"),
        ],
        rows,
    }
}

fn hinge_table(d: &DeploymentDynamics) -> DataTable {
    let mut head = vec![cell("hinge (every unit)"), cell("method")];
    for case in ["space", "1 g"] {
        for s in &d.strokes {
            head.push(num(format!("{}, {}", stroke_name(s), case)));
        }
    }
    let first = &d.strokes[0].space.hinges;
    let mut rows = Vec::new();
    for (i, h) in first.iter().enumerate() {
        for compliant in [true, false] {
            let mut row = vec![
                classed(h.joint.clone(), "mono"),
                cell(if compliant {
                    "compliant"
                } else {
                    "minimum-norm"
                }),
            ];
            for space in [true, false] {
                for s in &d.strokes {
                    let c = if space { &s.space } else { &s.ground };
                    let hs = if compliant {
                        &c.compliant_hinges
                    } else {
                        &c.hinges
                    };
                    row.push(num(hs.get(i).map_or("—".into(), |x| sig(x.force, 4))));
                }
            }
            rows.push(row);
        }
    }
    DataTable {
        caption: format!(
            "Peak hinge force |f| (N) over every unit and sampled instant, by method: compliant (from the stiffness of the ring's bars) and the minimum-norm rigid-body solution. The ring is overconstrained: {} of the {} hinges of the table are loaded by some state of self-stress (not determinate), and there the two methods differ by states of self-stress",
            first.iter().filter(|h| !h.determinate).count(),
            first.len()
        ),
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
