//! Deployment of the TSDAM unit and ring from stowed (scissor angle 12.54°) to the lock (80°)
//! in 53 s, driven through the central pivot O (O#1 in the ring), with every node's motion in
//! the unit frame and the ring frame. See [`DEPLOYMENT_CHOICES`] for what is chosen and why.
//!
//! The graph files (`graphs/tsdam-unit.toml`, `graphs/tsdam-ring.toml`) are built at the
//! generic reference φ = 25° (scissor 50°), where every joint value is 0. The input joint O
//! turns L2 relative to L1 about +Y (unit frame); L1 is at angle φ to Z on the C side and L2
//! at −φ on the A side, so a rotation q of L2 narrows the scissor: scissor = 50° − q. This is
//! [`joint_from_scissor`]; the tests confirm it against the closed-form lattice at every
//! sample (node positions in the unit frame to 1e−9).
//!
//! Every sample is solved by Newton continuation from the previous sample's configuration
//! (`Kinematics::position`), velocities and accelerations by the Lie-bracket method
//! (`Kinematics::motion`), and the frame-relative motion exactly by num-dual
//! ([`screwkit_kinematics::frames`]).

use crate::lattice::{LatticeError, Node, TsdamDimensions};
use crate::stats::{AdjacentUnits, Frame, NodeStat, Stat};
use nalgebra::Vector3;
use screwkit_graph::{BodyId, Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::frames::{Direction, FrameSpec, PathState, Primary, point_index};
use screwkit_kinematics::trajectory::{Profile, Trajectory, TrajectorySpec};
use screwkit_kinematics::{Kinematics, KinematicsError, MotionState};
use serde::Serialize;
use std::time::Instant;

mod summaries;
pub use summaries::*;

/// The single-unit graph file.
pub const UNIT_GRAPH: &str = include_str!("../../../graphs/tsdam-unit.toml");
/// The hub ring graph file.
pub const RING_GRAPH: &str = include_str!("../../../graphs/tsdam-ring.toml");
/// The scissor angle of the files' reference configuration (φ = 25°), degrees.
pub const REFERENCE_SCISSOR_DEG: f64 = 50.0;

/// What this module chooses where the paper leaves it open, as text for reports.
///
/// * **Drive.** The scissor angle 2φ of every unit goes from 12.54° (stowed) to 80° (the lock)
///   in 53 s (Table 3) along a motion profile s(τ), τ = t/53 s: 2φ(t) = 12.54° + 67.46°·s(τ).
///   The default is the quintic 10τ³ − 15τ⁴ + 6τ⁵ (rest to rest, zero acceleration at both
///   ends). The paper does not say how the SolidWorks motor was driven.
/// * **Input.** The central pivot O (O#1 in the ring; the hubs force the same φ in every unit),
///   joint value q = 50° − 2φ (the files' reference is 2φ = 50°).
/// * **Arrival at the lock.** 80° is a dead centre (the chords become straight, mobility 2 of
///   knee flutter, the deployment freedom lost). The quintic arrives with φ̇ = 0 and φ̈ = 0.
///   If the engine cannot solve the exact lock sample (its velocity problem is singular
///   there), the deployment says so in `failure`, keeps every sample before it, and records the
///   closest solvable instant found by bisection in `closest_to_lock` with the angle gap. The
///   knees' angular speed |β̇| = cos φ·|φ̇|/√(sin(φd − φ) sin(φd + φ)) (φd = 40°): under a
///   constant-rate drive it grows like 1/√(φd − φ) without bound; under the quintic
///   (φd − φ ∝ (T − t)³, φ̇ ∝ (T − t)²) it falls to 0 like √(T − t), but the knees' angular
///   acceleration still grows like 1/√(T − t): no profile with third-order contact reaches
///   the lock with bounded knee acceleration (it needs φd − φ = O((T − t)⁴)).
/// * **Retraction and the cycle.** The paper's cycle is 102 s, not 2 × 53 s, and it gives no
///   retraction law. We take the symmetric cycle, 53 s out and 53 s back (106 s): the
///   retraction is the deployment run backwards in time (positions mirrored in time,
///   velocities negated, accelerations unchanged), the knees folding outward again (leaving
///   the lock is a bifurcation: each knee may fold up or down; the stowed design folds them
///   outward). Statistics over the cycle equal those of the deployment. The paper's
///   "intermediate" state at 26 s is the deployment at t = 26 s (about 45.08° with the
///   quintic).
/// * **Frames.** Unit frame: origin O#k, X along E#k→Q#k, Z in the unit plane towards A#k.
///   Ring frame: origin at the centroid of the shared nodes E#k, E2#k (on the ring axis),
///   Z = centroid(E#) − centroid(E2#) (the axis, up), X towards O#1. Both are built from points
///   at every instant (no bar is fixed in either: the file's ground L1 turns relative to both).
/// * **Angular speed at a node.** That of the bar the node's point is attached to in the file
///   (see [`crate::stats::NodeStat`]), relative to the frame.
pub const DEPLOYMENT_CHOICES: &str = "Drive: scissor angle 2phi from 12.54 deg (stowed) to 80 deg (lock) in 53 s (Table 3) along a motion profile s(t/53 s), default quintic 10t^3-15t^4+6t^5 (rest to rest). Input: the central pivot O (O#1 in the ring; the hubs force one phi in every unit), joint value q = 50 deg - 2phi (reference 2phi = 50 deg). Lock: 80 deg is a dead centre (chords straight, the deployment freedom lost, two knee flutters); the quintic arrives with zero rate and acceleration; if the exact lock sample cannot be solved, the deployment reports it in `failure` and gives the closest solvable instant (bisection) with the angle gap. Knee angular speed cos(phi)|phidot|/sqrt(sin(40deg-phi)sin(40deg+phi)): unbounded like 1/sqrt(40deg-phi) with a constant-rate drive, -> 0 like sqrt(T-t) with the quintic, whose knee angular acceleration still grows like 1/sqrt(T-t). Cycle: the paper's 102 s is not 2x53 s and it gives no retraction law; we take the symmetric 53 s + 53 s = 106 s cycle, the retraction being the deployment reversed in time (velocities negated, accelerations unchanged, knees folding outward again); statistics over the cycle equal the deployment's. Intermediate state: t = 26 s. Frames: unit frame (origin O#k, X along E#k->Q#k, Z towards A#k in the unit plane), ring frame (origin at the centroid of the shared nodes E#k, E2#k, Z = centroid(E#) - centroid(E2#), X towards O#1). Angular speed at a node: the bar the node's point is attached to in the graph file, relative to the frame.";

/// The nodes of the statistics, in the paper's order (Table 6, Figs. 15–16) plus E2, Q2.
pub const STAT_NODES: [Node; 17] = [
    Node::A,
    Node::B,
    Node::C,
    Node::D,
    Node::E,
    Node::F,
    Node::G,
    Node::H,
    Node::I,
    Node::K,
    Node::L,
    Node::M,
    Node::N,
    Node::O,
    Node::Q,
    Node::E2,
    Node::Q2,
];

/// The joint value of O for a scissor angle (degrees): q = (50° − scissor) in radians.
pub fn joint_from_scissor(scissor_deg: f64) -> f64 {
    (REFERENCE_SCISSOR_DEG - scissor_deg).to_radians()
}

/// The scissor angle (degrees) for a joint value of O (radians).
pub fn scissor_from_joint(q: f64) -> f64 {
    REFERENCE_SCISSOR_DEG - q.to_degrees()
}

/// The bisection for the closest solvable instant before a failed sample stops when the
/// scissor angles of the solved and the failed probe differ by less than this (degrees).
pub const LOCK_BISECTION_DEG: f64 = 1e-9;

/// What a deployment does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeploymentSpec {
    /// Start scissor angle, degrees (12.54, stowed).
    pub from_scissor_deg: f64,
    /// End scissor angle, degrees (80, the lock).
    pub to_scissor_deg: f64,
    /// Seconds (53).
    pub duration: f64,
    /// Number of time steps (steps + 1 samples).
    pub steps: usize,
    /// Motion profile name (`constant`, `trapezoid`, `triangular`, `cycloidal`, `quintic`).
    pub profile: String,
}

impl Default for DeploymentSpec {
    /// The paper's deployment: 12.54° → 80° in 53 s, quintic, 106 steps (every 0.5 s, so
    /// t = 26 s is a sample).
    fn default() -> Self {
        Self {
            from_scissor_deg: crate::lattice::PAPER_STOWED_SCISSOR_DEG,
            to_scissor_deg: crate::lattice::PAPER_SCISSOR_DEG,
            duration: 53.0,
            steps: 106,
            profile: "quintic".into(),
        }
    }
}

impl DeploymentSpec {
    /// The profile, parsed.
    pub fn profile(&self) -> Result<Profile, DeploymentError> {
        self.profile
            .parse()
            .map_err(|e: screwkit_kinematics::trajectory::UnknownProfile| {
                DeploymentError::Spec(e.to_string())
            })
    }

    fn check(&self) -> Result<Profile, DeploymentError> {
        if self.steps == 0 {
            return Err(DeploymentError::Spec("steps must be at least 1".into()));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(DeploymentError::Spec(format!(
                "duration must be positive seconds, got {}",
                self.duration
            )));
        }
        for (w, v) in [
            ("from_scissor_deg", self.from_scissor_deg),
            ("to_scissor_deg", self.to_scissor_deg),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 80.0) {
                return Err(DeploymentError::Spec(format!(
                    "{w} must be in (0, 80] degrees (80 is the lock), got {v}"
                )));
            }
        }
        self.profile()
    }

    /// Time of sample `i`.
    pub fn time(&self, i: usize) -> f64 {
        if i == self.steps {
            self.duration
        } else {
            self.duration * i as f64 / self.steps as f64
        }
    }

    /// Scissor angle (degrees) and its first two time derivatives (deg/s, deg/s²) at
    /// normalised time τ ∈ [0, 1] (τ = 1 gives the end angle exactly).
    pub fn scissor_at_tau(&self, profile: Profile, tau: f64) -> [f64; 3] {
        let p = profile.eval(tau).over(self.duration);
        let travel = self.to_scissor_deg - self.from_scissor_deg;
        let value = if tau >= 1.0 {
            self.to_scissor_deg
        } else {
            self.from_scissor_deg + travel * p.s
        };
        [value, travel * p.ds, travel * p.dds]
    }
}

/// Why a deployment could not start.
#[derive(Debug, thiserror::Error)]
pub enum DeploymentError {
    /// The settings are out of range.
    #[error("deployment settings: {0}")]
    Spec(String),
    /// The unit or ring file could not be read or resolved.
    #[error("graph file: {0}")]
    Graph(String),
    /// The kinematics could not be built or driven.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A unit's or the ring's frame could not be built from its nodes.
    #[error("frame: {0}")]
    Frame(#[from] screwkit_kinematics::frames::FrameError),
    /// The closed-form lattice refused the dimensions or the angle.
    #[error(transparent)]
    Lattice(#[from] LatticeError),
    /// The first sample does not solve, so there is no deployment at all.
    #[error("the first sample (scissor {scissor_deg}°) cannot be solved: {cause}")]
    Start {
        /// Its scissor angle (deg).
        scissor_deg: f64,
        /// The solver's message.
        cause: String,
    },
}

/// One node of one unit, and where the engine has it.
#[derive(Debug, Clone, Serialize)]
pub struct NodeId {
    /// 1-based unit number (1 for the single unit).
    pub unit: usize,
    /// The paper's letter.
    pub node: String,
    /// Index of the node's point in the mechanism.
    #[serde(skip)]
    pub point: usize,
    /// Index of the bar the point is attached to (its body).
    #[serde(skip)]
    pub bar: BodyId,
    /// That bar's name (`L2`, `L2#3`).
    pub bar_name: String,
}

/// A node's motion in one frame at one instant (frame coordinates, SI). The angular parts are
/// those of the node's bar (see [`NodeId::bar`]) relative to the frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NodeKinematics {
    /// m.
    pub position: [f64; 3],
    /// m/s.
    pub velocity: [f64; 3],
    /// m/s².
    pub acceleration: [f64; 3],
    /// The bar's, rad/s.
    pub angular_velocity: [f64; 3],
    /// The bar's, rad/s².
    pub angular_acceleration: [f64; 3],
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl NodeKinematics {
    /// |v| (m/s).
    pub fn speed(&self) -> f64 {
        norm(&self.velocity)
    }
    /// |ω| (rad/s).
    pub fn angular_speed(&self) -> f64 {
        norm(&self.angular_velocity)
    }
    /// |a| (m/s²).
    pub fn acceleration_magnitude(&self) -> f64 {
        norm(&self.acceleration)
    }
    /// |α| (rad/s²).
    pub fn angular_acceleration_magnitude(&self) -> f64 {
        norm(&self.angular_acceleration)
    }
}

/// The closest solvable instant before a sample that could not be solved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LockApproach {
    /// Time of the closest solved instant, s.
    pub t: f64,
    /// Its scissor angle, degrees.
    pub scissor_deg: f64,
    /// The scissor angle of the sample that failed, degrees.
    pub failed_scissor_deg: f64,
    /// `failed_scissor_deg − scissor_deg`, degrees.
    pub gap_deg: f64,
    /// Time of the failed sample, s.
    pub failed_t: f64,
}

/// A computed deployment.
#[derive(Debug, Clone, Serialize)]
pub struct Deployment {
    /// What was asked.
    pub spec: DeploymentSpec,
    /// Number of units (1 for the single-unit file).
    pub units: usize,
    /// Whether this is the ring (then the ring frame is filled).
    pub ring: bool,
    /// Time of every solved sample, s.
    pub times: Vec<f64>,
    /// Scissor angle at every sample, degrees (the profile's value).
    pub scissor_deg: Vec<f64>,
    /// Scissor angle rate, deg/s.
    pub scissor_rate: Vec<f64>,
    /// Scissor angle acceleration, deg/s².
    pub scissor_accel: Vec<f64>,
    /// Scissor angle of unit 1 measured from the engine's node positions (the angle A–O–C
    /// between the bars L2 and L1), degrees: the check of [`joint_from_scissor`].
    pub measured_scissor_deg: Vec<f64>,
    /// Closure residual of every sample's position solve.
    pub residuals: Vec<f64>,
    /// Every freedom's value at every solved sample (the mechanism's freedom order): what
    /// places the bars in the report's 3D view ([`crate::view`]).
    #[serde(skip)]
    pub q: Vec<Vec<f64>>,
    /// The nodes, unit by unit (unit 1 first), each unit in [`Node::ALL`] order.
    pub nodes: Vec<NodeId>,
    /// `unit_frame[sample][node]`: each node in its own unit's frame.
    pub unit_frame: Vec<Vec<NodeKinematics>>,
    /// `ring_frame[sample][node]` (empty for the single unit).
    pub ring_frame: Vec<Vec<NodeKinematics>>,
    /// Where the deployment stopped short, if it did.
    pub closest_to_lock: Option<LockApproach>,
    /// Why it stopped short (`None`: every sample solved).
    pub failure: Option<String>,
    /// Wall-clock seconds spent solving.
    pub solve_seconds: f64,
}

impl Deployment {
    /// The node index of (unit, node), if present.
    pub fn node_index(&self, unit: usize, node: Node) -> Option<usize> {
        self.nodes
            .iter()
            .position(|n| n.unit == unit && n.node == node.name())
    }

    /// The sample nearest to time `t`.
    pub fn nearest(&self, t: f64) -> Option<usize> {
        (0..self.times.len()).min_by(|&a, &b| {
            (self.times[a] - t)
                .abs()
                .total_cmp(&(self.times[b] - t).abs())
        })
    }

    /// The frame's data, or `None` (the ring frame of the single unit).
    pub fn frame(&self, frame: Frame) -> Option<&Vec<Vec<NodeKinematics>>> {
        match frame {
            Frame::Unit => Some(&self.unit_frame),
            Frame::Ring if self.ring => Some(&self.ring_frame),
            Frame::Ring => None,
        }
    }

    /// The full symmetric cycle (see [`DEPLOYMENT_CHOICES`]): this deployment, then the same
    /// run backwards in time (velocities negated, accelerations unchanged), turning round at
    /// the last solved sample. Times run to twice the last solved time.
    pub fn cycle(&self) -> Deployment {
        let mut c = self.clone();
        let n = self.times.len();
        if n < 2 {
            return c;
        }
        let t_end = self.times[n - 1];
        let back = |d: &NodeKinematics| NodeKinematics {
            position: d.position,
            velocity: d.velocity.map(|x| -x),
            acceleration: d.acceleration,
            angular_velocity: d.angular_velocity.map(|x| -x),
            angular_acceleration: d.angular_acceleration,
        };
        for i in (0..n - 1).rev() {
            c.times.push(2.0 * t_end - self.times[i]);
            c.scissor_deg.push(self.scissor_deg[i]);
            c.scissor_rate.push(-self.scissor_rate[i]);
            c.scissor_accel.push(self.scissor_accel[i]);
            c.measured_scissor_deg.push(self.measured_scissor_deg[i]);
            c.residuals.push(self.residuals[i]);
            if let Some(q) = self.q.get(i) {
                c.q.push(q.clone());
            }
            c.unit_frame
                .push(self.unit_frame[i].iter().map(back).collect());
            if self.ring {
                c.ring_frame
                    .push(self.ring_frame[i].iter().map(back).collect());
            }
        }
        c
    }
}

/// Load a graph file's text with `param=value` overrides.
pub fn load_graph(
    name: &str,
    text: &str,
    overrides: &[&str],
) -> Result<Mechanism, DeploymentError> {
    let ov: Vec<ParamOverride> = overrides
        .iter()
        .map(|o| ParamOverride::parse(o).map_err(|e| DeploymentError::Graph(format!("{e:?}"))))
        .collect::<Result<_, _>>()?;
    load(&Source::new(name, text), &ov).map_err(|e| DeploymentError::Graph(format!("{e:?}")))
}

/// Deploy the single unit (`graphs/tsdam-unit.toml`, input O).
pub fn deploy_unit(spec: &DeploymentSpec) -> Result<Deployment, DeploymentError> {
    let m = load_graph("tsdam-unit.toml", UNIT_GRAPH, &[])?;
    deploy_mechanism(&m, 1, false, spec)
}

/// Deploy the hub ring of `units` units (`graphs/tsdam-ring.toml`, input O#1).
pub fn deploy_ring(units: usize, spec: &DeploymentSpec) -> Result<Deployment, DeploymentError> {
    if units < 3 {
        return Err(LatticeError::TooFewUnits(units).into());
    }
    let ov = format!("units={units}");
    let m = load_graph("tsdam-ring.toml", RING_GRAPH, &[&ov])?;
    deploy_mechanism(&m, units, true, spec)
}

struct Frames {
    unit: Vec<FrameSpec>,
    ring: Option<FrameSpec>,
}

fn suffix(ring: bool, k: usize) -> String {
    if ring { format!("#{k}") } else { String::new() }
}

/// The ring frame of a ring of `units` (see [`DEPLOYMENT_CHOICES`]): origin at the centroid
/// of the shared nodes E#k, E2#k, Z from the E2# centroid to the E# one, X towards O#1.
pub fn ring_frame_spec(
    model: &screwkit_kinematics::model::KinematicModel,
    units: usize,
) -> Result<FrameSpec, DeploymentError> {
    let pt = |name: String| point_index(model, &name);
    let tops: Vec<usize> = (1..=units)
        .map(|u| pt(format!("E#{u}")))
        .collect::<Result<_, _>>()?;
    let bottoms: Vec<usize> = (1..=units)
        .map(|u| pt(format!("E2#{u}")))
        .collect::<Result<_, _>>()?;
    let mut origin = tops.clone();
    origin.extend(&bottoms);
    Ok(FrameSpec {
        origin,
        x: Direction::Toward(vec![pt("O#1".into())?]),
        z: Direction::Between {
            from: bottoms,
            to: tops,
        },
        primary: Primary::Z,
    })
}

/// Deploy a mechanism with the TSDAM unit's point names (`O`, `A`, … or `O#k`, … in a ring of
/// `units`), driven through `O` / `O#1`.
pub fn deploy_mechanism(
    m: &Mechanism,
    units: usize,
    ring: bool,
    spec: &DeploymentSpec,
) -> Result<Deployment, DeploymentError> {
    let profile = spec.check()?;
    let mut k = Kinematics::new(m, &Topology::new(m))?;
    let input = if ring { "O#1" } else { "O" };
    k.set_inputs(&[input.to_string()])?;
    let model = &k.model;
    let pt = |name: String| point_index(model, &name);

    let mut nodes = Vec::new();
    let mut unit_specs = Vec::new();
    for u in 1..=units {
        let s = suffix(ring, u);
        for node in Node::ALL {
            let point = pt(format!("{}{s}", node.name()))?;
            let bar = model.point_body[point];
            nodes.push(NodeId {
                unit: u,
                node: node.name().to_string(),
                point,
                bar,
                bar_name: model.body_names[bar].clone(),
            });
        }
        unit_specs.push(FrameSpec::from_points(
            pt(format!("O{s}"))?,
            pt(format!("E{s}"))?,
            pt(format!("Q{s}"))?,
            Direction::Toward(vec![pt(format!("A{s}"))?]),
        ));
    }
    let ring_spec = if ring {
        Some(ring_frame_spec(model, units)?)
    } else {
        None
    };
    let frames = Frames {
        unit: unit_specs,
        ring: ring_spec,
    };
    let o = pt(format!("O{}", suffix(ring, 1)))?;
    let a = pt(format!("A{}", suffix(ring, 1)))?;
    let c = pt(format!("C{}", suffix(ring, 1)))?;

    let mut dep = Deployment {
        spec: spec.clone(),
        units,
        ring,
        times: Vec::new(),
        scissor_deg: Vec::new(),
        scissor_rate: Vec::new(),
        scissor_accel: Vec::new(),
        measured_scissor_deg: Vec::new(),
        residuals: Vec::new(),
        q: Vec::new(),
        nodes,
        unit_frame: Vec::new(),
        ring_frame: Vec::new(),
        closest_to_lock: None,
        failure: None,
        solve_seconds: 0.0,
    };
    let start = Instant::now();
    // The one driven-motion engine: O driven from the stowed to the deployed joint value
    // along the profile; the scissor angle is affine in it (joint_from_scissor).
    let trajectory = Trajectory::new(
        &k,
        TrajectorySpec {
            input: input.to_string(),
            from: joint_from_scissor(spec.from_scissor_deg),
            to: joint_from_scissor(spec.to_scissor_deg),
            duration: spec.duration,
            steps: spec.steps,
            profile,
        },
    )
    .map_err(|e| DeploymentError::Spec(e.to_string()))?;
    let k = trajectory.kinematics();
    // The commanded scissor angle and its rates at τ, as the deployment's columns.
    let scissor = |tau: f64| spec.scissor_at_tau(profile, tau);
    let mut q = k.reference();
    for s in trajectory.samples() {
        match s {
            Ok(sample) => {
                let i = sample.index;
                let s = scissor(i as f64 / spec.steps as f64);
                record(
                    &mut dep,
                    k,
                    &frames,
                    &sample.state,
                    sample.residual,
                    spec.time(i),
                    s,
                    (o, a, c),
                )?;
                q = sample.state.q;
            }
            Err(failure) => {
                let i = failure.index;
                let tau = i as f64 / spec.steps as f64;
                let [s_fail, ..] = scissor(tau);
                let cause = failure.cause.to_string();
                if failure.approach || i == 0 {
                    return Err(DeploymentError::Start {
                        scissor_deg: s_fail,
                        cause,
                    });
                }
                // Bisect between the last solved τ and this one for the closest solvable.
                let mut lo = (i - 1) as f64 / spec.steps as f64;
                let mut hi = tau;
                let mut best: Option<(f64, f64)> = None;
                let mut qb = q.clone();
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let gap = scissor(hi)[0] - scissor(lo)[0];
                    if mid <= lo || mid >= hi || gap.abs() < LOCK_BISECTION_DEG {
                        break;
                    }
                    match trajectory.solve_at_fraction(mid, &qb) {
                        Ok(probe) => {
                            lo = mid;
                            qb = probe.state.q;
                            best = Some((mid, scissor(mid)[0]));
                        }
                        Err(_) => hi = mid,
                    }
                }
                let (t_best, s_best) = match best {
                    Some((tb, sb)) => (tb * spec.duration, sb),
                    None => (dep.times[i - 1], dep.scissor_deg[i - 1]),
                };
                dep.closest_to_lock = Some(LockApproach {
                    t: t_best,
                    scissor_deg: s_best,
                    failed_scissor_deg: s_fail,
                    gap_deg: s_fail - s_best,
                    failed_t: spec.time(i),
                });
                dep.failure = Some(format!(
                    "sample {i} at t = {:.6} s (scissor {s_fail:.6}°) cannot be solved: {cause}; \
                     the closest solvable instant found (bisection to {LOCK_BISECTION_DEG:e}°) is t = {t_best:.9} s (scissor \
                     {s_best:.9}°), {:.3e}° short; samples up to t = {:.6} s are kept",
                    spec.time(i),
                    s_fail - s_best,
                    dep.times[i - 1],
                ));
                break;
            }
        }
    }
    dep.solve_seconds = start.elapsed().as_secs_f64();
    Ok(dep)
}

#[allow(clippy::too_many_arguments)]
fn record(
    dep: &mut Deployment,
    k: &Kinematics,
    frames: &Frames,
    state: &MotionState,
    residual: f64,
    t: f64,
    s: [f64; 3],
    oac: (usize, usize, usize),
) -> Result<(), DeploymentError> {
    let path = PathState::new(&k.model, &k.geometry, &state.q, &state.qd, &state.qdd);
    let unit_frames = frames
        .unit
        .iter()
        .map(|f| path.frame(f))
        .collect::<Result<Vec<_>, _>>()?;
    let of = |frame: &screwkit_kinematics::frames::MovingFrame, n: &NodeId| {
        let p = path.relative_point(frame, n.point);
        let b = path.relative_body(frame, n.bar);
        NodeKinematics {
            position: p.position.into(),
            velocity: p.velocity.into(),
            acceleration: p.acceleration.into(),
            angular_velocity: b.angular_velocity.into(),
            angular_acceleration: b.angular_acceleration.into(),
        }
    };
    dep.unit_frame.push(
        dep.nodes
            .iter()
            .map(|n| of(&unit_frames[n.unit - 1], n))
            .collect(),
    );
    if let Some(rs) = &frames.ring {
        let rf = path.frame(rs)?;
        dep.ring_frame
            .push(dep.nodes.iter().map(|n| of(&rf, n)).collect());
    }
    let (o, a, c) = oac;
    let p = |i: usize| state.points[i].position;
    let (oa, oc): (Vector3<f64>, Vector3<f64>) = (p(a) - p(o), p(c) - p(o));
    dep.measured_scissor_deg.push(oa.angle(&oc).to_degrees());
    dep.times.push(t);
    dep.scissor_deg.push(s[0]);
    dep.scissor_rate.push(s[1]);
    dep.scissor_accel.push(s[2]);
    dep.residuals.push(residual);
    dep.q.push(state.q.clone());
    Ok(())
}
