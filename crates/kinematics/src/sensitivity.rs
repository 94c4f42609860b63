//! Exact design sensitivities: derivatives of a solved state with respect to one graph-file
//! param, the inputs' values, rates and accelerations held fixed.
//!
//! The param is seeded as a dual number `p + ε` ([`Mechanism::param_values`] with a leaf
//! override), so every param whose expression uses it follows, and the reference screws and
//! points come out as `Geometry<Dual64>`. Then the implicit function theorem, level by level,
//! each a linear solve with the passive Jacobian J_P already known from the motion solve (the
//! inputs' derivatives are zero):
//!
//! * position, r(q, p) = 0 (conditioned loop-local log of each loop's product):
//!   dq_P/dp = −J_P⁺ ∂r/∂p, with ∂r/∂p the ε part of r at the real q and the dual geometry and
//!   J_P = ∂r/∂q_P from [`residual_and_jacobian`] — the same function of the same coordinates;
//! * velocity, J(q, p) q̇ = 0 (conditioned world screws): dq̇_P/dp = −J_P⁺ ε[J(q + ε q′, p + ε) q̇];
//! * acceleration, J q̈ + c(q, q̇, p) = 0 with c the Lie-bracket bias:
//!   dq̈_P/dp = −J_P⁺ ε[J(q + ε q′, p + ε) q̈ + c(q + ε q′, q̇ + ε q̇′, p + ε)];
//! * points: position, velocity and acceleration evaluated with dual q, q̇, q̈ and geometry;
//!   the speed's derivative is d|v|/dp = v·v′/|v|.
//!
//! Everything is exact arithmetic on the dual parts; nothing is differenced. J_P⁺ is the
//! truncated-SVD minimum-norm solve of the motion solver, so idle freedoms (an RSSR coupler's
//! spin) get derivative 0, as they get rate 0. Every right-hand side must lie in the range of
//! J_P: a param whose change the mechanism cannot follow at first order (one that breaks the
//! special geometry of an overconstrained linkage, as Bennett's condition) is reported as an
//! error rather than answered with a least-squares number.

use crate::closure::{condition, loop_residuals, residual_and_jacobian};
use crate::error::KinematicsError;
use crate::lsq::{LeastSquares, relative_residual};
use crate::model::{Geometry, KinematicModel, body_poses, world_screws};
use crate::motion::{JACOBIAN_TOLERANCE, MotionState, VelocityProblem};
use crate::solve::Kinematics;
use faer::{Mat, Par};
use nalgebra::Vector3;
use num_dual::Dual64;
use screwkit_graph::{FreedomId, Mechanism};
use screwkit_screw::{Scalar, Twist};

/// A right-hand side counts as outside the range of J_P when the least-squares residual is
/// above this fraction of it (roundoff leaves ~1e-14) ...
const RANGE_TOLERANCE: f64 = 1e-7;
/// ... or of this floor (conditioned units per unit of the param), whichever is larger: a
/// right-hand side that is itself roundoff (∂r/∂p at the reference, or for a param that only
/// scales the mechanism) cannot be judged relatively.
const RANGE_FLOOR: f64 = 1e-5;

/// Derivatives of one named point's motion with respect to the param.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSensitivity {
    /// d(position)/dp (ground frame).
    pub position: Vector3<f64>,
    /// d(velocity)/dp.
    pub velocity: Vector3<f64>,
    /// d(acceleration)/dp.
    pub acceleration: Vector3<f64>,
    /// d|v|/dp. `None` where the point is at rest but its velocity's derivative is not zero:
    /// |v| has a kink there (its one-sided derivatives are ±|dv/dp|).
    pub speed: Option<f64>,
}

/// Derivatives of a solved state with respect to one param, inputs held fixed.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// The param, as named in the file.
    pub param: String,
    /// The params that change with it at first order through their expressions (itself
    /// first).
    pub dependents: Vec<String>,
    /// Whether the param reaches the geometry at all. A param that does not (a module count,
    /// an unused value) has every derivative zero.
    pub enters_geometry: bool,
    /// dq/dp for every freedom (0 for the inputs).
    pub q: Vec<f64>,
    /// dq̇/dp for every freedom.
    pub qd: Vec<f64>,
    /// dq̈/dp for every freedom.
    pub qdd: Vec<f64>,
    /// For every named point, in model order.
    pub points: Vec<PointSensitivity>,
    /// Largest relative residual |J_P x + b| / max(|b|, 1e-5) of the three linear solves:
    /// roundoff when the mechanism follows the param (above 1e-7 is refused).
    pub residual: f64,
}

/// The index of a param by name, or an error listing the file's params.
pub fn param_index(m: &Mechanism, param: &str) -> Result<usize, KinematicsError> {
    m.params
        .iter()
        .position(|p| p.name == param)
        .ok_or_else(|| {
            KinematicsError::BadInput(format!(
                "`{param}` is not a param of `{}` (params: {})",
                m.name,
                param_names(m)
            ))
        })
}

/// The file's params, comma-separated in file order (overridden ones last), for messages.
pub fn param_names(m: &Mechanism) -> String {
    if m.params.is_empty() {
        return "none; the file has no [params]".to_string();
    }
    let mut params: Vec<_> = m.params.iter().collect();
    params.sort_by_key(|p| p.span.as_ref().map_or(usize::MAX, |s| s.start));
    params
        .iter()
        .map(|p| p.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The params' values with `param` seeded as `value + ε`: the params that depend on it carry
/// its derivative.
pub fn seeded_params(m: &Mechanism, param: &str) -> Result<Vec<Dual64>, KinematicsError> {
    let i = param_index(m, param)?;
    let name = m.params[i].name.clone();
    let value = m.params[i].value;
    Ok(m.param_values::<Dual64>(&|p| (p.name == name).then(|| Dual64::new(value, 1.0)))?)
}

/// The reference geometry in dual numbers, seeded in `param`.
pub fn dual_geometry(m: &Mechanism, param: &str) -> Result<Geometry<Dual64>, KinematicsError> {
    let params = seeded_params(m, param)?;
    Geometry::new(m, &params)
}

/// Sensitivities of `state` (solved with `k`, built from `m`) with respect to `param`.
pub fn sensitivity(
    m: &Mechanism,
    k: &Kinematics,
    state: &MotionState,
    param: &str,
) -> Result<Sensitivity, KinematicsError> {
    let params = seeded_params(m, param)?;
    let dependents: Vec<String> = m
        .params
        .iter()
        .zip(&params)
        .filter(|(p, v)| p.name == param || v.eps != 0.0)
        .map(|(p, _)| p.name.clone())
        .collect();
    let geo_d = Geometry::new(m, &params)?;
    check_same_geometry(&k.geometry, &geo_d)?;
    let mut s = sensitivity_with_geometry(
        &k.model,
        &k.geometry,
        &geo_d,
        &k.inputs,
        &state.q,
        &state.qd,
        &state.qdd,
        k.options.par,
    )
    .map_err(|e| match e {
        KinematicsError::BadInput(why) => KinematicsError::BadInput(format!(
            "the sensitivity to `{param}` does not exist here: {why}"
        )),
        other => other,
    })?;
    s.param = param.to_string();
    s.dependents = dependents;
    Ok(s)
}

impl Kinematics {
    /// Sensitivities of `state` with respect to the param `param` of `m` (the mechanism this
    /// was built from). See `sensitivity`.
    pub fn sensitivity(
        &self,
        m: &Mechanism,
        state: &MotionState,
        param: &str,
    ) -> Result<Sensitivity, KinematicsError> {
        sensitivity(m, self, state, param)
    }
}

/// The dual geometry must be the plain geometry plus ε parts: guards against a `Kinematics`
/// built from another mechanism or other param values.
fn check_same_geometry(
    geo: &Geometry<f64>,
    geo_d: &Geometry<Dual64>,
) -> Result<(), KinematicsError> {
    let same = geo.screws.len() == geo_d.screws.len()
        && geo.points.len() == geo_d.points.len()
        && geo.screws.iter().zip(&geo_d.screws).all(|(a, b)| {
            (a.to_vector() - b.value().to_vector()).amax() <= 1e-12 * (1.0 + a.to_vector().amax())
        })
        && geo
            .points
            .iter()
            .zip(&geo_d.points)
            .all(|(a, b)| (a - b.map(|x| x.re)).amax() <= 1e-12 * (1.0 + a.amax()));
    if same {
        Ok(())
    } else {
        Err(KinematicsError::BadInput(
            "the solver's geometry is not the mechanism's at its param values: build the \
             Kinematics from the same Mechanism"
                .to_string(),
        ))
    }
}

/// The sensitivities for a geometry already seeded with one ε direction (`geo_d`, whose real
/// part is `geo`), at the solved state `q`, `qd`, `qdd` with `inputs` held, factorising on
/// `par`'s threads.
#[allow(clippy::too_many_arguments)]
pub fn sensitivity_with_geometry(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    geo_d: &Geometry<Dual64>,
    inputs: &[FreedomId],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    par: Par,
) -> Result<Sensitivity, KinematicsError> {
    crate::constraint::check_dense_model(model)?;
    let n = model.freedom_count();
    let enters_geometry = geo_d
        .screws
        .iter()
        .any(|s| s.to_vector().iter().any(|x| x.eps != 0.0))
        || geo_d.points.iter().any(|p| p.iter().any(|x| x.eps != 0.0));
    let passive: Vec<usize> = (0..n)
        .filter(|&f| !inputs.contains(&FreedomId::new(f)))
        .collect();
    let mut worst = 0.0f64;

    // Position: loop-local conditioned residual, J_P by the closure's own Jacobian.
    let q_re: Vec<Dual64> = q.iter().map(|&x| Dual64::from(x)).collect();
    let dr_dp: Vec<f64> = loop_residuals(model, geo_d, &q_re)
        .iter()
        .flat_map(|r| condition(r, &model.center, model.length_scale))
        .map(|x| x.eps)
        .collect();
    let (_, jp_local) = residual_and_jacobian(model, geo, q, &passive);
    let local = LeastSquares::new(&jp_local, JACOBIAN_TOLERANCE, par)?;
    let dq = passive_solve(
        &local, &jp_local, &passive, n, &dr_dp, "position", &mut worst,
    )?;

    // Velocity: world constraint J(q, p) q̇ = 0.
    let problem = VelocityProblem::new(model, geo, q, inputs, par)?;
    let q_d = duals(q, &dq);
    let poses_d = body_poses(model, geo_d, &q_d);
    let screws_d = world_screws(model, geo_d, &poses_d, &q_d);
    let qd_re: Vec<Dual64> = qd.iter().map(|&x| Dual64::from(x)).collect();
    let rhs_v: Vec<f64> = constraint_rows(model, &screws_d, &qd_re)
        .iter()
        .map(|x| x.eps)
        .collect();
    let dqd = passive_solve(
        &problem.factor,
        &problem.j_passive,
        &passive,
        n,
        &rhs_v,
        "velocity",
        &mut worst,
    )?;

    // Acceleration: J q̈ + c(q, q̇) = 0.
    let qd_d = duals(qd, &dqd);
    let qdd_re: Vec<Dual64> = qdd.iter().map(|&x| Dual64::from(x)).collect();
    let rhs_a: Vec<f64> = constraint_rows(model, &screws_d, &qdd_re)
        .iter()
        .zip(bracket_bias(model, &screws_d, &qd_d))
        .map(|(a, b)| (*a + b).eps)
        .collect();
    let dqdd = passive_solve(
        &problem.factor,
        &problem.j_passive,
        &passive,
        n,
        &rhs_a,
        "acceleration",
        &mut worst,
    )?;

    // Points, with everything dual.
    let qdd_d = duals(qdd, &dqdd);
    let points = point_motion(model, geo_d, &q_d, &qd_d, &qdd_d)
        .into_iter()
        .map(|[x, v, a]| {
            let eps = |u: Vector3<Dual64>| u.map(|c| c.eps);
            let (v, dv) = (v.map(|c| c.re), eps(v));
            let speed = v.norm();
            let speed = if speed > 0.0 {
                Some(v.dot(&dv) / speed)
            } else if dv.amax() == 0.0 {
                Some(0.0)
            } else {
                None
            };
            PointSensitivity {
                position: eps(x),
                velocity: dv,
                acceleration: eps(a),
                speed,
            }
        })
        .collect();
    Ok(Sensitivity {
        param: String::new(),
        dependents: Vec::new(),
        enters_geometry,
        q: dq,
        qd: dqd,
        qdd: dqdd,
        points,
        residual: worst,
    })
}

/// x_P = −J_P⁺ rhs, checked to solve the system; the full vector back (inputs 0).
fn passive_solve(
    factor: &LeastSquares,
    jp: &Mat<f64>,
    passive: &[usize],
    n: usize,
    rhs: &[f64],
    level: &str,
    worst: &mut f64,
) -> Result<Vec<f64>, KinematicsError> {
    let b: Vec<f64> = rhs.iter().map(|x| -x).collect();
    let xp = factor.solve(&b);
    let rel = relative_residual(jp, &xp, &b, RANGE_FLOOR);
    *worst = worst.max(rel);
    if rel > RANGE_TOLERANCE {
        return Err(KinematicsError::BadInput(format!(
            "the {level} closure cannot follow a change of it (relative residual {rel:.1e}): \
             it is part of a special geometry that lets the mechanism move (as an \
             overconstrained linkage's proportions) and the params that use it do not keep \
             that geometry, so for other values the mechanism cannot move like this"
        )));
    }
    let mut x = vec![0.0; n];
    for (k, &f) in passive.iter().enumerate() {
        x[f] = xp[k];
    }
    Ok(x)
}

fn duals(re: &[f64], eps: &[f64]) -> Vec<Dual64> {
    re.iter()
        .zip(eps)
        .map(|(&r, &e)| Dual64::new(r, e))
        .collect()
}

/// The conditioned world-frame constraint J x = Σ_loop ±S_f x_f (6 rows per loop) for current
/// world screws `screws`, in any scalar. With x = q̇ it is the velocity closure.
pub fn constraint_rows<T: Scalar>(model: &KinematicModel, screws: &[Twist<T>], x: &[T]) -> Vec<T> {
    let mut out = Vec::with_capacity(6 * model.loops.len());
    for factors in &model.loops {
        let mut sum = Twist::zero();
        for f in factors {
            sum += screws[f.freedom].scale(T::cst(f.sign) * x[f.freedom]);
        }
        out.extend(condition(&sum, &model.center, model.length_scale));
    }
    out
}

/// The Lie-bracket bias Σ_{i<j} [q̇_i S_i, q̇_j S_j] of every loop, conditioned, in any scalar
/// (as [`crate::motion::lie_bias`]).
pub fn bracket_bias<T: Scalar>(model: &KinematicModel, screws: &[Twist<T>], qd: &[T]) -> Vec<T> {
    let mut out = Vec::with_capacity(6 * model.loops.len());
    for factors in &model.loops {
        let mut running = Twist::zero();
        let mut bias = Twist::zero();
        for f in factors {
            let s = screws[f.freedom].scale(T::cst(f.sign) * qd[f.freedom]);
            bias += running.bracket(&s);
            running += s;
        }
        out.extend(condition(&bias, &model.center, model.length_scale));
    }
    out
}

/// Every named point's [position, velocity, acceleration] (ground frame) from joint positions,
/// rates and accelerations, by the twist method of [`crate::motion::motion_of`], in any scalar.
pub fn point_motion<T: Scalar>(
    model: &KinematicModel,
    geo: &Geometry<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Vec<[Vector3<T>; 3]> {
    let poses = body_poses(model, geo, q);
    let screws = world_screws(model, geo, &poses, q);
    let n = model.body_names.len();
    let mut twist = vec![Twist::<T>::zero(); n];
    let mut accel = vec![Twist::<T>::zero(); n];
    for &b in &model.tree_order[1..] {
        let (joint, parent) = model.parent[b].expect("tree parent");
        let mut v = twist[parent];
        let mut a = accel[parent];
        for f in model.crossing(joint, parent) {
            let s = screws[f.freedom].scale(T::cst(f.sign));
            let sv = s.scale(qd[f.freedom]);
            a = a + s.scale(qdd[f.freedom]) + v.bracket(&sv);
            v += sv;
        }
        twist[b] = v;
        accel[b] = a;
    }
    model
        .point_body
        .iter()
        .zip(&geo.points)
        .map(|(&b, p_ref)| {
            let p = poses[b].transform_point(p_ref);
            let (w, v) = (twist[b].w, twist[b].v);
            let (alpha, a) = (accel[b].w, accel[b].v);
            let pd = v + w.cross(&p);
            let pdd = a + alpha.cross(&p) + w.cross(&pd);
            [p, pd, pdd]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::lie_bias;
    use screwkit_graph::{Source, Topology, load};

    fn four_bar() -> (Mechanism, Kinematics) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../graphs/four-bar.toml");
        let m = load(
            &Source::new("four-bar.toml", std::fs::read_to_string(path).unwrap()),
            &[],
        )
        .unwrap();
        let k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
        (m, k)
    }

    #[test]
    fn generic_forms_agree_with_the_f64_solver() {
        let (_, k) = four_bar();
        let c = k.position(&k.reference(), &[1.0]).unwrap();
        let s = k.motion(&c.q, &[1.3], &[-0.7]).unwrap();
        let problem =
            VelocityProblem::new(&k.model, &k.geometry, &c.q, &k.inputs, k.options.par).unwrap();
        // The velocity closure holds; the generic bias is the solver's.
        let jqd = constraint_rows(&k.model, &problem.screws, &s.qd);
        assert!(jqd.iter().all(|x| x.abs() < 1e-13), "{jqd:?}");
        let mine = bracket_bias(&k.model, &problem.screws, &s.qd);
        let theirs = lie_bias(&k.model, &problem.screws, &s.qd);
        assert_eq!(mine, theirs);
        let jqdd = constraint_rows(&k.model, &problem.screws, &s.qdd);
        for (a, b) in jqdd.iter().zip(&mine) {
            assert!((a + b).abs() < 1e-12);
        }
        let pts = point_motion(&k.model, &k.geometry, &s.q, &s.qd, &s.qdd);
        for (p, got) in s.points.iter().zip(&pts) {
            assert!((p.position - got[0]).amax() < 1e-15);
            assert!((p.velocity - got[1]).amax() < 1e-15);
            assert!((p.acceleration - got[2]).amax() < 1e-15);
        }
    }

    #[test]
    fn dependents_follow_the_seeded_param() {
        let (m, k) = four_bar();
        let c = k.position(&k.reference(), &[0.5]).unwrap();
        let s = k.motion(&c.q, &[1.0], &[0.0]).unwrap();
        let sens = k.sensitivity(&m, &s, "a").unwrap();
        assert!(sens.enters_geometry);
        assert_eq!(sens.dependents[0], "a");
        for d in ["Ax", "Ay", "e", "phi", "gamma", "Bx", "By"] {
            assert!(sens.dependents.iter().any(|x| x == d), "{d}");
        }
        assert!(!sens.dependents.iter().any(|x| x == "b" || x == "p"));
        assert_eq!(sens.q[k.inputs[0]], 0.0);
        assert!(sens.residual < 1e-10, "{}", sens.residual);
        let err = k.sensitivity(&m, &s, "nosuch").unwrap_err().to_string();
        assert!(err.contains("params: d, a, b, c, theta"), "{err}");
    }
}
