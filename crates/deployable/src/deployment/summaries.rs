//! What a deployment's samples add up to: every node's statistics, the adjacent units' comparison,
//! and the knees' angular speed in closed form along a drive (the check of the solved ones).

use super::*;

/// Statistics of every node of `units` (1-based) in `frame`, in [`STAT_NODES`] order, unit by
/// unit. Empty for the ring frame of the single unit or for units the deployment lacks.
/// Over the solved samples only: if the exact lock sample failed, the span ends one step
/// short of it (the time average is over that span).
pub fn node_stats(dep: &Deployment, frame: Frame, units: &[usize]) -> Vec<NodeStat> {
    let Some(data) = dep.frame(frame) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for &u in units {
        for node in STAT_NODES {
            let Some(i) = dep.node_index(u, node) else {
                continue;
            };
            let series = |f: fn(&NodeKinematics) -> f64| -> Vec<f64> {
                data.iter().map(|s| f(&s[i])).collect()
            };
            out.push(NodeStat {
                frame,
                unit: u,
                node: node.name().to_string(),
                v: Stat::of(&dep.times, &series(NodeKinematics::speed)),
                w: Stat::of(&dep.times, &series(NodeKinematics::angular_speed)),
                a: Stat::of(&dep.times, &series(NodeKinematics::acceleration_magnitude)),
                e: Stat::of(
                    &dep.times,
                    &series(NodeKinematics::angular_acceleration_magnitude),
                ),
            });
        }
    }
    out
}

/// The Sec. 8.2 comparison of units 1 and 2: MSE and RMSE between their |v| and |a| time
/// series over every node of [`STAT_NODES`] and every sample, in `frame`. NaN (with the
/// reason in the description) if the deployment has fewer than two units or lacks the frame.
pub fn adjacent_units(dep: &Deployment, frame: Frame) -> AdjacentUnits {
    let nan = |why: String| AdjacentUnits {
        mse_velocity: f64::NAN,
        rmse_velocity: f64::NAN,
        mse_acceleration: f64::NAN,
        rmse_acceleration: f64::NAN,
        description: why,
    };
    if dep.units < 2 {
        return nan("a single unit has no adjacent unit".into());
    }
    let Some(data) = dep.frame(frame) else {
        return nan(format!("the deployment has no {frame} frame"));
    };
    let (mut sv, mut sa, mut n) = (0.0, 0.0, 0usize);
    let (mut max_v, mut max_a) = (0.0f64, 0.0f64);
    for node in STAT_NODES {
        let (Some(i1), Some(i2)) = (dep.node_index(1, node), dep.node_index(2, node)) else {
            continue;
        };
        for s in data {
            let dv = s[i1].speed() - s[i2].speed();
            let da = s[i1].acceleration_magnitude() - s[i2].acceleration_magnitude();
            sv += dv * dv;
            sa += da * da;
            max_v = max_v.max(dv.abs());
            max_a = max_a.max(da.abs());
            n += 1;
        }
    }
    let mse_v = sv / n as f64;
    let mse_a = sa / n as f64;
    let max_res = dep.residuals.iter().copied().fold(0.0f64, f64::max);
    AdjacentUnits {
        mse_velocity: mse_v,
        rmse_velocity: mse_v.sqrt(),
        mse_acceleration: mse_a,
        rmse_acceleration: mse_a.sqrt(),
        description: format!(
            "unit 1 vs unit 2 of the {units}-unit ring, {frame} frame: |v| (m/s) and |a| (m/s^2) \
             of the {nn} nodes {nodes} over {ns} samples ({n} pairs); largest |difference| \
             {max_v:.3e} m/s and {max_a:.3e} m/s^2. The hub ring deploys with one freedom and \
             every unit at the same phi, and unit 2 is unit 1 turned by 2pi/{units} about the ring \
             axis: in the ring frame (built from all units' shared nodes, so symmetric) and in \
             each unit's own frame the two units' speeds are equal exactly, and what remains is \
             the roundoff of the position solve (largest closure residual {max_res:.1e}). The \
             paper's MSE 0.002775 / RMSE 0.05267 (velocity) and 1.089e-5 / 0.0033 \
             (acceleration) are differences between two SolidWorks runs, not kinematics.",
            units = dep.units,
            nn = STAT_NODES.len(),
            nodes = STAT_NODES.map(|n| n.name()).join(" "),
            ns = data.len(),
        ),
    }
}

/// The knee bar's angular motion in the closed form. The chord half L3 (A→B) is at angle β
/// above the line of the chord ends A–C, cos β = a sin φ / L3 = sin φ / sin φd (φd the lock,
/// eqs. 1–2), so with R = sin(φd − φ)·sin(φd + φ) = sin²φd − sin²φ:
///
/// ```text
/// β̇ = −cos φ · φ̇ / √R
/// β̈ = (sin φ · φ̇² − cos φ · φ̈)/√R − cos²φ · sin φ · φ̇² / R^{3/2}
/// ```
///
/// Returns (β̇, β̈) in rad/s, rad/s² (in the unit frame the bar turns about −Y at β̇: its
/// angular velocity is (0, −β̇, 0)). `None` at or beyond the lock (R ≤ 0), where β̇ is infinite
/// unless φ̇ = 0 and β̈ is unbounded.
pub fn knee_closed_form(
    dims: &TsdamDimensions<f64>,
    phi: f64,
    phi_dot: f64,
    phi_ddot: f64,
) -> Option<(f64, f64)> {
    let lock = dims.lock_half_angle();
    let r = (lock - phi).sin() * (lock + phi).sin();
    if r.is_nan() || r <= 0.0 {
        return None;
    }
    let (s, c) = phi.sin_cos();
    let root = r.sqrt();
    let rate = -c * phi_dot / root;
    let accel =
        (s * phi_dot * phi_dot - c * phi_ddot) / root - c * c * s * phi_dot * phi_dot / (r * root);
    Some((rate, accel))
}

/// The knees' angular speed along a drive, in the closed form: per sample time, scissor angle
/// (degrees), |β̇| (rad/s) and |β̈| (rad/s²); `None` where the knee is at the lock.
#[derive(Debug, Clone, Serialize)]
pub struct KneeSeries {
    /// The drive's profile name (`quintic`, `constant`).
    pub profile: String,
    /// s.
    pub times: Vec<f64>,
    /// deg.
    pub scissor_deg: Vec<f64>,
    /// |β̇| (rad/s).
    pub angular_speed: Vec<Option<f64>>,
    /// |β̈| (rad/s²).
    pub angular_acceleration: Vec<Option<f64>>,
}

/// The closed-form knee speed series of a drive (for plotting constant vs quintic).
pub fn knee_series(spec: &DeploymentSpec) -> Result<KneeSeries, DeploymentError> {
    let profile = spec.check()?;
    let dims = TsdamDimensions::from_paper();
    let mut out = KneeSeries {
        profile: profile.name().to_string(),
        times: Vec::new(),
        scissor_deg: Vec::new(),
        angular_speed: Vec::new(),
        angular_acceleration: Vec::new(),
    };
    for i in 0..=spec.steps {
        let tau = i as f64 / spec.steps as f64;
        let [s, sd, sdd] = spec.scissor_at_tau(profile, tau);
        let kc = knee_closed_form(
            &dims,
            0.5 * s.to_radians(),
            0.5 * sd.to_radians(),
            0.5 * sdd.to_radians(),
        );
        out.times.push(spec.time(i));
        out.scissor_deg.push(s);
        out.angular_speed.push(kc.map(|x| x.0.abs()));
        out.angular_acceleration.push(kc.map(|x| x.1.abs()));
    }
    Ok(out)
}
