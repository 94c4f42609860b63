//! A driven sweep of the first input about the reference configuration: the motion that the
//! generic report plots.
//!
//! The first input is driven out from the reference, once down and once up, by the one
//! driven-motion engine ([`Trajectory`], at a constant unit rate, every sample continued from
//! the last); the other inputs are held at the reference. Every sample carries the points'
//! velocities per unit input rate. A side that fails (singular configuration, no assembly)
//! stops there, keeps what it reached, and says where and why.

use crate::solve::Kinematics;
use crate::trajectory::{Profile, Trajectory, TrajectorySpec};
use nalgebra::Vector3;
use screwkit_graph::{FreedomId, Mechanism};

/// Each side of a revolute sweep.
pub const ANGULAR_SPAN: f64 = std::f64::consts::FRAC_PI_3;
/// Each side of a prismatic sweep, as a fraction of the mechanism's length scale (the RMS
/// distance of its joints from their centre).
pub const LINEAR_FRACTION: f64 = 0.3;
/// Steps on each side of the reference for a small mechanism (1° for a rotation).
pub const STEPS: usize = 60;

/// Steps on each side for a mechanism of `freedoms` joint variables: every step is a Newton
/// continuation and a velocity solve whose cost grows with the size, so large mechanisms get
/// coarser steps (1°, 2°, 3°, 6° for a rotation). Deterministic by design: a report's bytes
/// never depend on the machine's speed.
pub fn default_steps(freedoms: usize) -> usize {
    match freedoms {
        0..=24 => STEPS,
        25..=60 => STEPS / 2,
        61..=120 => STEPS / 3,
        _ => STEPS / 6,
    }
}

/// The mechanism at one value of the driven input.
#[derive(Debug, Clone)]
pub struct SweepSample {
    /// The driven input's value (displacement from the reference; rad or m).
    pub input: f64,
    /// Every freedom's value.
    pub q: Vec<f64>,
    /// Every named point's position, and its velocity per unit input rate.
    pub points: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Every joint's `at` point, carried by the joint's first body.
    pub joints: Vec<Vector3<f64>>,
}

/// Where one side of the sweep stopped early.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepStop {
    /// The last value reached (displacement from the reference).
    pub reached: f64,
    /// The value it was stepping to.
    pub target: f64,
    /// Why it stopped.
    pub reason: String,
}

/// The sweep of the first input.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The driven freedom (index into the model's freedoms) and its label.
    pub freedom: FreedomId,
    /// The driven freedom's label.
    pub label: String,
    /// Whether the input is a translation (m) rather than a rotation (rad).
    pub linear: bool,
    /// The span asked for on each side, and the steps to it.
    pub span: f64,
    /// Steps to the span on each side.
    pub steps: usize,
    /// Samples in increasing input order, the reference among them.
    pub samples: Vec<SweepSample>,
    /// The side below the reference, if it stopped early.
    pub stop_below: Option<SweepStop>,
    /// The side above the reference, if it stopped early.
    pub stop_above: Option<SweepStop>,
    /// Labels of the other inputs, held at the reference.
    pub held: Vec<String>,
}

/// Why there is no sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum NoSweep {
    /// The file has no `[input]`.
    NoInputs,
    /// The motion at the reference could not be solved (underactuated, inconsistent inputs).
    AtReference(String),
}

/// A sweep of `k`'s first input over ±[`ANGULAR_SPAN`] (rotation) or ±[`LINEAR_FRACTION`] of
/// the length scale (translation), `steps` steps per side.
pub fn sweep(m: &Mechanism, k: &Kinematics, steps: usize) -> Result<Sweep, NoSweep> {
    let Some(freedom) = k.inputs.first().copied() else {
        return Err(NoSweep::NoInputs);
    };
    let f = &k.model.freedoms[freedom];
    let linear = is_translation(m, k, freedom);
    let span = if linear {
        nice(LINEAR_FRACTION * k.model.length_scale)
    } else {
        ANGULAR_SPAN
    };
    let steps = steps.max(1);
    let params = m.param_values_f64();
    let joint_at = m
        .joint_positions::<f64>(&params)
        .map_err(|e| NoSweep::AtReference(e.to_string()))?;
    let to_sample = |s: &crate::trajectory::Sample| -> SweepSample {
        // Per unit input rate: the velocity is linear in the rate, and each side runs at ±1.
        let per_rate = 1.0 / s.input[1];
        SweepSample {
            input: s.input[0],
            q: s.state.q.clone(),
            points: s
                .state
                .points
                .iter()
                .map(|p| (p.position, p.velocity * per_rate))
                .collect(),
            joints: m
                .joints
                .iter()
                .zip(&joint_at)
                .map(|(j, at)| s.state.bodies[j.bodies[0]].pose.transform_point(at))
                .collect(),
        }
    };
    // One side: from the reference to `direction · span` at unit rate (duration = span).
    let side =
        |direction: f64| -> Result<(Trajectory<'_>, Vec<SweepSample>, Option<SweepStop>), NoSweep> {
            let spec = TrajectorySpec {
                input: f.label.clone(),
                from: 0.0,
                to: direction * span,
                duration: span,
                steps,
                profile: Profile::Constant,
            };
            let traj = Trajectory::holding_other_inputs(k, spec)
                .map_err(|e| NoSweep::AtReference(e.to_string()))?;
            let (samples, stop) = match traj.run(|_| {}) {
                Ok(samples) => (samples, None),
                Err(e) if e.samples.is_empty() => {
                    return Err(NoSweep::AtReference(e.failure.cause.to_string()));
                }
                Err(e) => {
                    let reached = e.samples.last().map_or(0.0, |s| s.input[0]);
                    let stop = SweepStop {
                        reached,
                        target: e.failure.value,
                        reason: e.failure.cause.to_string(),
                    };
                    (e.samples, Some(stop))
                }
            };
            let samples = samples.iter().map(to_sample).collect();
            Ok((traj, samples, stop))
        };
    let (traj, mut below, stop_below) = side(-1.0)?;
    let (_, above, stop_above) = side(1.0)?;
    // Both sides start at the reference: keep it once, between them.
    below.reverse();
    let mut samples = below;
    samples.extend(above.into_iter().skip(1));
    Ok(Sweep {
        freedom,
        label: f.label.clone(),
        linear,
        span,
        steps,
        samples,
        stop_below,
        stop_above,
        held: traj.held(),
    })
}

/// `x` rounded down to 1, 2 or 5 times a power of ten.
pub fn nice(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let m = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    m * p
}

/// Whether freedom `f` of `k` is a translation (a prismatic joint, or a cylindrical joint's
/// second freedom) rather than a rotation.
pub fn is_translation(m: &Mechanism, k: &Kinematics, f: FreedomId) -> bool {
    let f = &k.model.freedoms[f];
    m.joints[f.joint].kind.is_translation(f.index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert!((nice(0.037) - 0.02).abs() < 1e-15);
        assert_eq!(nice(7.0), 5.0);
        assert_eq!(nice(1.0), 1.0);
    }
}
