//! Deployment dynamics of the TSDAM ring: the drive torque at O#1, the energies and the hinge
//! forces along the deployment from stowed (12.54°) to the lock (80°), over the paper's 53 s
//! stroke and faster ones, in space (no gravity) and in a 1 g ground test with the ring axis
//! vertical. The paper gives no dynamics: every number here is ours.
//!
//! Mass: the ring's bars as uniform tubes of the graph's default `[structure]` (40 × 2 mm
//! al7075-T6, [`screwkit_structure::mass::member_mass`]); hubs, hinges, the mesh and the drive's
//! own inertia are not modelled. Motion: each stroke is its own run of the one trajectory
//! engine ([`Trajectory`]), the scissor angle along the profile as in [`crate::deployment`];
//! the dynamics of every sample is [`InverseDynamics`] (virtual power, sparse).
//!
//! **Mount.** The file grounds bar L1#1, whose attitude turns with φ relative to the ring
//! axis. Here the ring is held at the top hub between units 1 and 2 ([`MOUNT`]): by the ring's
//! symmetry each hub keeps its attitude in the ring frame (its two axes are the normals of
//! unit planes that keep their angles), so with the hub fixed the ring axis stays along world
//! z through the stroke ([`DeploymentDynamics::axis_tilt`] measures it), and a 1 g test has
//! gravity −g ẑ along the axis. No gravity offloading: the mount carries the whole weight.
//!
//! **The lock.** The last sample of a stroke, the lock itself, is not solved: there the
//! deployment freedom is lost and the torque is unbounded. The knees' speed per unit drive
//! rate grows like 1/√(φd − φ), so the inertia the drive sees grows like 1/(φd − φ), and the
//! quintic approaches with φd − φ ∝ (T − t)³ and φ̈ ∝ (T − t): the torque grows like
//! (T − t)⁻² while the power stays finite. The sizing figure is the main stroke's peak
//! (t ≤ [`MAIN_STROKE`]·T); the last solved sample shows the growth.
//!
//! **Hinge forces.** The ring is overconstrained (states of self-stress at every
//! configuration): its rigid-body hinge forces are not unique. Two solutions are given at every
//! hinge-force sample, side by side: the minimum-norm one
//! ([`screwkit_kinematics::dynamics::reactions`], least Σ |m|² + L²|f|²), and the compliant one
//! from the stiffness of the ring's `[structure]` — the same 40 × 2 mm tubes whose masses drive
//! the dynamics — by [`screwkit_structure::reactions`]: the frame model of the ring at that
//! configuration with the drive held and the mount clamped, each bar's d'Alembert wrench at its
//! anchor nearest its centre of mass, one static solve. Both balance every body; they differ by
//! states of self-stress, and the compliant one is the split a ring of these elastic bars
//! carries (the hinges themselves rigid, the hubs rigid blocks).
//!
//! At equal fractions of the stroke every stroke passes through the same configurations (the
//! position solve does not depend on the speed), so one factorisation of a configuration serves
//! the six load cases (three strokes, space and 1 g): the SVD of the loop-closure matrix for the
//! minimum-norm wrenches, and the frame model's stiffness, factored once, for the compliant
//! ones. That is checked sample by sample, and a stroke whose configuration differs gets its
//! own. The stiffness is *not* reused across configurations: it follows the bars' directions,
//! which turn by tens of degrees over the stroke, so each hinge-force sample builds and
//! factors its own frame (0.1–0.25 s of CPU for the 12-unit ring in a release build, six
//! cases included: the report's 21 samples added 1.8 s and 5.3 s of CPU to its 11.5–17 s in
//! two measurements on a loaded machine). How well every
//! `reaction_every`-th sample catches the peaks is checked against every sample in
//! crates/deployable/tests/dynamics.rs.

use crate::deployment::{RING_GRAPH, joint_from_scissor, scissor_from_joint};
use nalgebra::Vector3;
use screwkit_graph::structure::{MaterialSpec, SectionSpec};
use screwkit_graph::{Mechanism, Source, Topology, load};
use screwkit_kinematics::dynamics::{DriveState, DynamicsError, Reactions};
use screwkit_kinematics::frames::point_index;
use screwkit_kinematics::trajectory::{Profile, Trajectory, TrajectorySpec};
use screwkit_kinematics::{InverseDynamics, Kinematics, KinematicsError, MassModel, MotionState};
use screwkit_structure::reactions::{CompliantReactions, compliant_reactions_of_cases};
use serde::Serialize;

/// The body the ring is held by: the top hub between units 1 and 2 (at Q#1 = E#2).
pub const MOUNT: &str = "hubT#1";
/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.80665;
/// The main stroke ends at this fraction of the duration; beyond it the torque grows towards
/// the lock's singularity.
pub const MAIN_STROKE: f64 = 0.95;
/// Two strokes share a configuration's factorisation when their joint values at equal
/// fractions differ by at most this (rad or m).
pub const SAME_CONFIGURATION: f64 = 1e-9;

/// What the dynamics study does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsSpec {
    /// Units of the ring (the paper's 12).
    pub units: usize,
    /// Start and end scissor angles, degrees (12.54 stowed, 80 the lock).
    pub from_scissor_deg: f64,
    /// End scissor angle, degrees.
    pub to_scissor_deg: f64,
    /// Stroke durations, s (53, 10, 2).
    pub strokes: Vec<f64>,
    /// Motion profile name (quintic).
    pub profile: String,
    /// Time steps of every stroke; the samples are k = 0 … steps − 1 (the lock, k = steps, is
    /// not solved).
    pub steps: usize,
    /// Hinge forces at every this many samples (and at the last solved one).
    pub reaction_every: usize,
    /// The body held fixed.
    pub mount: String,
    /// m/s², along −z in the ground test.
    pub gravity: f64,
}

impl Default for DynamicsSpec {
    fn default() -> Self {
        Self {
            units: 12,
            from_scissor_deg: crate::lattice::PAPER_STOWED_SCISSOR_DEG,
            to_scissor_deg: crate::lattice::PAPER_SCISSOR_DEG,
            strokes: vec![53.0, 10.0, 2.0],
            profile: "quintic".into(),
            steps: 100,
            reaction_every: 5,
            mount: MOUNT.into(),
            gravity: GRAVITY,
        }
    }
}

/// Why the dynamics study failed.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsStudyError {
    /// The settings are out of range.
    #[error("dynamics settings: {0}")]
    Spec(String),
    /// The ring file could not be read or resolved.
    #[error("graph file: {0}")]
    Graph(String),
    /// The bars' masses could not be derived from the file's `[structure]`.
    #[error("member masses: {0}")]
    Mass(String),
    /// The kinematics could not be built.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A sample of a stroke does not solve.
    #[error("the {duration} s stroke at t = {t} s: {cause}")]
    Sample {
        /// The stroke's duration (s).
        duration: f64,
        /// The sample's time (s).
        t: f64,
        /// The solver's message.
        cause: String,
    },
    /// The inverse dynamics failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The ring's frame could not be built from its nodes.
    #[error(transparent)]
    Frame(#[from] screwkit_kinematics::frames::FrameError),
    /// The compliant hinge forces failed at a sample.
    #[error("compliant hinge forces, the {duration} s stroke at t = {t} s: {cause}")]
    Compliant {
        /// The stroke's duration (s).
        duration: f64,
        /// The sample's time (s).
        t: f64,
        /// The frame model's message.
        cause: String,
    },
}

/// A value and when it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// In the unit of the quantity.
    pub value: f64,
    /// s.
    pub t: f64,
}

/// The largest force and moment one hinge of the unit carries, over every unit and every
/// sample with hinge forces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HingePeak {
    /// The joint's id in the unit (`O`, `Q_L10`, …), without the unit's `#k`.
    pub joint: String,
    /// |f| (N), where and when.
    pub force: f64,
    /// The copy that carries it (`O#3`).
    pub force_joint: String,
    /// When (s).
    pub force_t: f64,
    /// |m| about the hinge's point (N·m).
    pub moment: f64,
    /// Whether the rigid-body equations fix every copy's wrench (none loaded by a state of
    /// self-stress).
    pub determinate: bool,
}

/// One load case (space or 1 g) of one stroke, per sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadCase {
    /// Drive torque at O#1, N·m (the generalised force of the input; the input turns L2#1
    /// relative to L1#1, q = 50° − 2φ).
    pub tau: Vec<f64>,
    /// J.
    pub kinetic: Vec<f64>,
    /// J (zero datum at the world origin).
    pub potential: Vec<f64>,
    /// W, τ q̇.
    pub power: Vec<f64>,
    /// ∫ power dt from t = 0 (trapezoid), J.
    pub work: Vec<f64>,
    /// Largest |τ| over the main stroke (t ≤ [`MAIN_STROKE`]·T).
    pub peak_tau: Peak,
    /// τ at the last solved sample (the approach to the lock).
    pub last_tau: Peak,
    /// The largest kinetic energy (J).
    pub peak_kinetic: Peak,
    /// The power of largest magnitude (W).
    pub peak_power: Peak,
    /// The force the mount exerts on the ring at each sample with hinge forces (N): the
    /// determinate sum of its hinges' forces.
    pub mount_force: Vec<[f64; 3]>,
    /// Per joint of the unit, in file order: the minimum-norm wrenches.
    pub hinges: Vec<HingePeak>,
    /// The same from the structure's stiffness (compliant), at the same samples.
    pub compliant_hinges: Vec<HingePeak>,
    /// At each sample with hinge forces, the largest hinge |f| over the ring (N): minimum-norm
    /// and compliant.
    pub largest_force: Vec<f64>,
    /// The same, compliant.
    pub largest_compliant_force: Vec<f64>,
}

/// One stroke: the motion and both load cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeDynamics {
    /// s.
    pub duration: f64,
    /// Every solved sample: time (s), fraction t/T, scissor angle (deg), input value (rad)
    /// and rate (rad/s).
    pub times: Vec<f64>,
    /// t/T.
    pub fraction: Vec<f64>,
    /// deg.
    pub scissor_deg: Vec<f64>,
    /// rad.
    pub q: Vec<f64>,
    /// rad/s.
    pub qd: Vec<f64>,
    /// The samples with hinge forces.
    pub reaction_samples: Vec<usize>,
    /// No gravity.
    pub space: LoadCase,
    /// 1 g along −z, the ring held by its mount.
    pub ground: LoadCase,
}

/// The study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeploymentDynamics {
    /// What was asked.
    pub spec: DynamicsSpec,
    /// kg, every bar.
    pub total_mass: f64,
    /// Bodies with mass (bars) of all bodies.
    pub massive_bodies: usize,
    /// Every body of the ring.
    pub bodies: usize,
    /// `al7075-t6` and its density (kg/m³); the section as text (`tube 40 × 2 mm`).
    pub material: String,
    /// kg/m³.
    pub density: f64,
    /// The bars' tube, as text.
    pub section: String,
    /// One per duration of the spec, in its order.
    pub strokes: Vec<StrokeDynamics>,
    /// States of self-stress at the hinge-force samples (the fewest and the most found).
    pub self_stress_min: usize,
    /// The most.
    pub self_stress_max: usize,
    /// Largest angle between the ring axis (centroid of the top shared nodes minus that of the
    /// bottom ones) and world z over the first stroke, rad.
    pub axis_tilt: f64,
    /// Largest difference of joint values between strokes at equal fractions (rad).
    pub configuration_spread: f64,
    /// The compliant solves' checks.
    pub compliant: CompliantChecks,
}

/// What the compliant solves say about themselves, worst over every sample and case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompliantChecks {
    /// Frame models built and factored (one per distinct configuration sampled).
    pub factorisations: usize,
    /// Nodes, elements and links of the frame model.
    pub size: [usize; 3],
    /// Largest ‖f − K u‖ / ‖f‖ of a static solve.
    pub residual: f64,
    /// Largest power of a hinge's wrench on its released motion, relative (zero at
    /// equilibrium).
    pub release_residual: f64,
    /// Smallest relative eigenvalue of a stiffness (≈ 1 / its condition number).
    pub smallest_relative_eigenvalue: f64,
}

/// The ring file with the default `[structure]`, held at `spec.mount`.
pub fn ring_with_structure(spec: &DynamicsSpec) -> Result<Mechanism, DynamicsStudyError> {
    let text = format!("{RING_GRAPH}\n[structure]\n");
    let ov = screwkit_graph::ParamOverride::parse(&format!("units={}", spec.units))
        .map_err(|e| DynamicsStudyError::Graph(format!("{e:?}")))?;
    let mut m = load(&Source::new("tsdam-ring.toml + [structure]", &text), &[ov])
        .map_err(|e| DynamicsStudyError::Graph(format!("{e:?}")))?;
    m.ground = m.body_index(&spec.mount).ok_or_else(|| {
        DynamicsStudyError::Spec(format!("no body `{}` to mount the ring by", spec.mount))
    })?;
    Ok(m)
}

/// One stroke's samples (the lock excluded) with the drive state of both load cases.
struct Run {
    duration: f64,
    states: Vec<MotionState>,
    times: Vec<f64>,
    space: Vec<DriveState>,
    ground: Vec<DriveState>,
}

/// Compute the study.
pub fn deployment_dynamics(spec: &DynamicsSpec) -> Result<DeploymentDynamics, DynamicsStudyError> {
    if spec.steps < 2 || spec.reaction_every == 0 || spec.strokes.is_empty() {
        return Err(DynamicsStudyError::Spec(
            "at least 2 steps, a positive reaction_every and one stroke".into(),
        ));
    }
    let profile: Profile =
        (spec.profile.parse()).map_err(|e: screwkit_kinematics::trajectory::UnknownProfile| {
            DynamicsStudyError::Spec(e.to_string())
        })?;
    let m = ring_with_structure(spec)?;
    let bodies = screwkit_structure::mass::member_mass(&m)
        .map_err(|e| DynamicsStudyError::Mass(e.to_string()))?;
    let total_mass = bodies.iter().map(|b| b.mass).sum();
    let massive_bodies = bodies.iter().filter(|b| !b.is_massless()).count();
    let (material, density, section) = describe_structure(&m);
    let with_gravity = |g: f64| -> Result<InverseDynamics, DynamicsStudyError> {
        let mass = MassModel {
            bodies: bodies.clone(),
            gravity: Vector3::new(0.0, 0.0, -g),
        };
        InverseDynamics::with_mass(&m, mass).map_err(|e| DynamicsStudyError::Graph(e.to_string()))
    };
    let (space, ground) = (with_gravity(0.0)?, with_gravity(spec.gravity)?);

    let mut k = Kinematics::new(&m, &Topology::new(&m))?;
    k.set_inputs(&["O#1".to_string()])?;
    let mut runs = Vec::new();
    for &duration in &spec.strokes {
        runs.push(run_stroke(&k, spec, profile, duration, &space, &ground)?);
    }
    let axis_tilt = axis_tilt(&k, &runs[0].states, spec.units)?;
    let configuration_spread = (runs.iter().skip(1))
        .flat_map(|r| r.states.iter().zip(&runs[0].states))
        .flat_map(|(a, b)| a.q.iter().zip(&b.q).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);

    let n = runs[0].states.len();
    let mut picks: Vec<usize> = (0..n).step_by(spec.reaction_every).collect();
    if picks.last() != Some(&(n - 1)) {
        picks.push(n - 1);
    }
    // reactions[stroke][pick] = (space, ground), minimum-norm and compliant
    let mut reactions: Vec<Vec<(Reactions, Reactions)>> = vec![Vec::new(); runs.len()];
    let mut compliant: Vec<Vec<(CompliantReactions, CompliantReactions)>> =
        vec![Vec::new(); runs.len()];
    let mut checks = CompliantChecks {
        factorisations: 0,
        size: [0; 3],
        residual: 0.0,
        release_residual: 0.0,
        smallest_relative_eigenvalue: f64::INFINITY,
    };
    let (mut self_stress_min, mut self_stress_max) = (usize::MAX, 0usize);
    for &i in &picks {
        let base = &runs[0].states[i];
        let shared: Vec<usize> = (0..runs.len())
            .filter(|&s| same_configuration(&runs[s].states[i], base))
            .collect();
        let mut groups: Vec<(usize, Vec<usize>)> = vec![(0, shared.clone())];
        groups.extend(
            (0..runs.len())
                .filter(|s| !shared.contains(s))
                .map(|s| (s, vec![s])),
        );
        for (at, members) in groups {
            let drives: Vec<&DriveState> = (members.iter())
                .flat_map(|&s| [&runs[s].space[i], &runs[s].ground[i]])
                .collect();
            let state = &runs[at].states[i];
            let r = ground
                .reactions_of_cases(&k, state, &drives)
                .map_err(|e| sample_error(&runs[at], i, e))?;
            let c = compliant_reactions_of_cases(&m, &k, &ground, state, &drives, &r[0]).map_err(
                |e| DynamicsStudyError::Compliant {
                    duration: runs[at].duration,
                    t: runs[at].times[i],
                    cause: e.to_string(),
                },
            )?;
            checks.factorisations += 1;
            for x in &c {
                checks.size = x.size;
                checks.residual = checks.residual.max(x.residual);
                checks.release_residual = checks.release_residual.max(x.release_residual);
                checks.smallest_relative_eigenvalue = checks
                    .smallest_relative_eigenvalue
                    .min(x.smallest_relative_eigenvalue);
            }
            let mut it = r.into_iter();
            let mut ic = c.into_iter();
            for &s in &members {
                let (a, b) = (it.next(), it.next());
                if let (Some(a), Some(b)) = (a, b) {
                    self_stress_min = self_stress_min.min(a.states);
                    self_stress_max = self_stress_max.max(a.states);
                    reactions[s].push((a, b));
                }
                if let (Some(a), Some(b)) = (ic.next(), ic.next()) {
                    compliant[s].push((a, b));
                }
            }
        }
    }

    let strokes = (runs.iter().zip(&reactions).zip(&compliant))
        .map(|((run, r), c)| stroke(&k, spec, run, &picks, r, c))
        .collect();
    Ok(DeploymentDynamics {
        spec: spec.clone(),
        total_mass,
        massive_bodies,
        bodies: bodies.len(),
        material,
        density,
        section,
        strokes,
        self_stress_min: self_stress_min.min(self_stress_max),
        self_stress_max,
        axis_tilt,
        configuration_spread,
        compliant: checks,
    })
}

fn sample_error(run: &Run, i: usize, e: impl std::fmt::Display) -> DynamicsStudyError {
    DynamicsStudyError::Sample {
        duration: run.duration,
        t: run.times[i],
        cause: e.to_string(),
    }
}

fn same_configuration(a: &MotionState, b: &MotionState) -> bool {
    a.q.iter()
        .zip(&b.q)
        .all(|(x, y)| (x - y).abs() <= SAME_CONFIGURATION)
}

/// Drive O#1 over one stroke, the lock sample excluded, with both load cases' drive states.
fn run_stroke(
    k: &Kinematics,
    spec: &DynamicsSpec,
    profile: Profile,
    duration: f64,
    space: &InverseDynamics,
    ground: &InverseDynamics,
) -> Result<Run, DynamicsStudyError> {
    let trajectory = Trajectory::new(
        k,
        TrajectorySpec {
            input: "O#1".into(),
            from: joint_from_scissor(spec.from_scissor_deg),
            to: joint_from_scissor(spec.to_scissor_deg),
            duration,
            steps: spec.steps,
            profile,
        },
    )
    .map_err(|e| DynamicsStudyError::Spec(e.to_string()))?;
    let kt = trajectory.kinematics();
    let mut run = Run {
        duration,
        states: Vec::new(),
        times: Vec::new(),
        space: Vec::new(),
        ground: Vec::new(),
    };
    // The lock (k = steps) is a dead centre: the engine cannot solve it, and the torque there
    // is unbounded (module docs).
    for sample in trajectory.samples().take(spec.steps) {
        let s = sample.map_err(|e| DynamicsStudyError::Sample {
            duration,
            t: e.t,
            cause: e.to_string(),
        })?;
        run.times.push(s.t);
        let fail = |e: DynamicsError| DynamicsStudyError::Sample {
            duration,
            t: s.t,
            cause: e.to_string(),
        };
        run.space.push(space.at(kt, &s.state).map_err(fail)?);
        run.ground.push(ground.at(kt, &s.state).map_err(fail)?);
        run.states.push(s.state);
    }
    Ok(run)
}

/// The largest angle between the ring axis and world z along a run.
fn axis_tilt(
    k: &Kinematics,
    states: &[MotionState],
    units: usize,
) -> Result<f64, DynamicsStudyError> {
    let pts = |prefix: &str| -> Result<Vec<usize>, screwkit_kinematics::frames::FrameError> {
        (1..=units)
            .map(|u| point_index(&k.model, &format!("{prefix}#{u}")))
            .collect()
    };
    let (tops, bottoms) = (pts("E")?, pts("E2")?);
    let mut worst = 0.0f64;
    for s in states {
        let sum = |ix: &[usize]| {
            ix.iter()
                .map(|&i| s.points[i].position)
                .sum::<Vector3<f64>>()
        };
        let axis = sum(&tops) - sum(&bottoms);
        worst = worst.max(axis.angle(&Vector3::z()));
    }
    Ok(worst)
}

fn stroke(
    k: &Kinematics,
    spec: &DynamicsSpec,
    run: &Run,
    picks: &[usize],
    reactions: &[(Reactions, Reactions)],
    compliant: &[(CompliantReactions, CompliantReactions)],
) -> StrokeDynamics {
    let f = k.inputs[0];
    let q: Vec<f64> = run.states.iter().map(|s| s.q[f]).collect();
    let qd: Vec<f64> = run.states.iter().map(|s| s.qd[f]).collect();
    let space: Vec<&Reactions> = reactions.iter().map(|r| &r.0).collect();
    let ground: Vec<&Reactions> = reactions.iter().map(|r| &r.1).collect();
    let cs: Vec<&CompliantReactions> = compliant.iter().map(|r| &r.0).collect();
    let cg: Vec<&CompliantReactions> = compliant.iter().map(|r| &r.1).collect();
    StrokeDynamics {
        duration: run.duration,
        fraction: run.times.iter().map(|t| t / run.duration).collect(),
        scissor_deg: q.iter().map(|&x| scissor_from_joint(x)).collect(),
        q,
        qd,
        reaction_samples: picks.to_vec(),
        space: load_case(k, spec, run, &run.space, picks, &space, &cs),
        ground: load_case(k, spec, run, &run.ground, picks, &ground, &cg),
        times: run.times.clone(),
    }
}

fn load_case(
    k: &Kinematics,
    spec: &DynamicsSpec,
    run: &Run,
    drive: &[DriveState],
    picks: &[usize],
    reactions: &[&Reactions],
    compliant: &[&CompliantReactions],
) -> LoadCase {
    let t = &run.times;
    let tau: Vec<f64> = drive.iter().map(|d| d.tau[0]).collect();
    let power: Vec<f64> = drive.iter().map(|d| d.power).collect();
    let mut work = vec![0.0; t.len()];
    for i in 1..t.len() {
        work[i] = work[i - 1] + 0.5 * (power[i - 1] + power[i]) * (t[i] - t[i - 1]);
    }
    let peak = |v: &[f64], upto: f64| -> Peak {
        (0..v.len())
            .filter(|&i| t[i] <= upto)
            .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
            .map_or(Peak { value: 0.0, t: 0.0 }, |i| Peak {
                value: v[i],
                t: t[i],
            })
    };
    let main = MAIN_STROKE * run.duration + 1e-9;
    let last = t.len() - 1;
    let kinetic: Vec<f64> = drive.iter().map(|d| d.kinetic).collect();
    let times: Vec<f64> = picks.iter().map(|&i| t[i]).collect();
    LoadCase {
        peak_tau: peak(&tau, main),
        last_tau: Peak {
            value: tau[last],
            t: t[last],
        },
        peak_kinetic: peak(&kinetic, f64::INFINITY),
        peak_power: peak(&power, f64::INFINITY),
        mount_force: reactions.iter().map(|r| mount_force(k, r)).collect(),
        hinges: hinge_peaks(&wrenches_of(reactions), &times, spec.units),
        compliant_hinges: hinge_peaks(
            &compliant_wrenches(reactions, compliant),
            &times,
            spec.units,
        ),
        largest_force: largest(&wrenches_of(reactions)),
        largest_compliant_force: largest(&compliant_wrenches(reactions, compliant)),
        potential: drive.iter().map(|d| d.potential).collect(),
        kinetic,
        tau,
        power,
        work,
    }
}

/// The force of the mount on the ring: Σ over the mount's hinges of the force on the body
/// beyond it.
fn mount_force(k: &Kinematics, r: &Reactions) -> [f64; 3] {
    let g = k.model.ground;
    let mut f = Vector3::zeros();
    for (j, rj) in r.joints.iter().enumerate() {
        let [a, b] = k.model.joint_bodies[j];
        // A reaction acts on the joint's second body, from its first.
        if a == g {
            f += rj.force;
        } else if b == g {
            f -= rj.force;
        }
    }
    [f.x, f.y, f.z]
}

/// One hinge's wrench at one sample: joint id, force (N), moment (N·m), determinate.
type HingeWrench<'a> = (&'a str, Vector3<f64>, Vector3<f64>, bool);

/// The minimum-norm wrenches of each sample.
fn wrenches_of<'a>(reactions: &[&'a Reactions]) -> Vec<Vec<HingeWrench<'a>>> {
    (reactions.iter())
        .map(|r| {
            (r.joints.iter())
                .map(|j| (j.joint.as_str(), j.force, j.moment, j.determinate))
                .collect()
        })
        .collect()
}

/// The compliant wrenches of each sample, with the rigid-body equations' determinacy.
fn compliant_wrenches<'a>(
    reactions: &[&'a Reactions],
    compliant: &[&'a CompliantReactions],
) -> Vec<Vec<HingeWrench<'a>>> {
    (reactions.iter().zip(compliant))
        .map(|(r, c)| {
            (r.joints.iter().zip(&c.joints))
                .map(|(j, cj)| (cj.joint.as_str(), cj.force, cj.moment, j.determinate))
                .collect()
        })
        .collect()
}

/// The largest |f| over the ring at each sample.
fn largest(samples: &[Vec<HingeWrench<'_>>]) -> Vec<f64> {
    (samples.iter())
        .map(|s| s.iter().map(|w| w.1.norm()).fold(0.0, f64::max))
        .collect()
}

/// Peaks per joint of the unit (`id#k` → `id`), over every copy and sample.
fn hinge_peaks(samples: &[Vec<HingeWrench<'_>>], times: &[f64], units: usize) -> Vec<HingePeak> {
    let mut out: Vec<HingePeak> = Vec::new();
    let base = |id: &str| -> String {
        match id.rsplit_once('#') {
            Some((b, n)) if n.parse::<usize>().is_ok_and(|n| n >= 1 && n <= units) => b.into(),
            _ => id.into(),
        }
    };
    for (r, &t) in samples.iter().zip(times) {
        for &(joint, force, moment, determinate) in r {
            let name = base(joint);
            let i = match out.iter().position(|h| h.joint == name) {
                Some(i) => i,
                None => {
                    out.push(HingePeak {
                        joint: name,
                        force: 0.0,
                        force_joint: joint.to_string(),
                        force_t: t,
                        moment: 0.0,
                        determinate: true,
                    });
                    out.len() - 1
                }
            };
            let h = &mut out[i];
            let (f, m) = (force.norm(), moment.norm());
            if f > h.force {
                (h.force, h.force_joint, h.force_t) = (f, joint.to_string(), t);
            }
            h.moment = h.moment.max(m);
            h.determinate &= determinate;
        }
    }
    out
}

/// The material's name and density and the default section, as the report states them.
fn describe_structure(m: &Mechanism) -> (String, f64, String) {
    let Some(s) = &m.structure else {
        return ("none".into(), 0.0, "none".into());
    };
    let (name, rho) = match &s.material.value {
        MaterialSpec::Named(n) => (
            n.clone(),
            screwkit_structure::Material::named(n).map_or(f64::NAN, |x| x.rho),
        ),
        MaterialSpec::Values { rho, .. } => ("given values".into(), *rho),
    };
    let section = match s.section.value {
        SectionSpec::Tube { outer, wall } => format!("tube {} × {} mm", mm(outer), mm(wall)),
        SectionSpec::Solid { diameter } => format!("solid {} mm", mm(diameter)),
        SectionSpec::Generic { area, .. } => format!("area {area} m²"),
    };
    (name, rho, section)
}

/// Metres as millimetres to the micrometre (0.04 → `40`, not `40.00000000000001`).
fn mm(x: f64) -> String {
    let t = format!("{:.3}", x * 1e3);
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}
