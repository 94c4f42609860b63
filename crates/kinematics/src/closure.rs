//! Loop-closure residuals and their Jacobians.
//!
//! Each loop's product of exponentials P(q) is the identity when the loop is closed; the
//! residual is log P ∈ se(3), which is zero exactly then. Its exact Jacobian is
//! dexp⁻¹(log P) · [Ad(P_<f) (±ξ_f)]: the spatial velocity of P from each factor, mapped through
//! the inverse left Jacobian of SE(3). Rows are conditioned like the constraint matrix (about
//! the joints' centroid, linear parts divided by the length scale) so that one tolerance fits
//! every size of mechanism.

use crate::model::{Geometry, KinematicModel, factor_transform};
use faer::Mat;
use nalgebra::Vector3;
use screwkit_screw::{Scalar, Transform, Twist, dexp_inv};

/// Conditioned coordinates of a twist: about `center`, linear part over `scale`.
pub fn condition<T: Scalar>(t: &Twist<T>, center: &Vector3<f64>, scale: f64) -> [T; 6] {
    let c = center.map(T::cst);
    let v = (t.v + t.w.cross(&c)) / T::cst(scale);
    [t.w.x, t.w.y, t.w.z, v.x, v.y, v.z]
}

/// log of every loop's product of exponentials (loop-local frame).
pub fn loop_residuals<T: Scalar>(
    model: &KinematicModel,
    geo: &Geometry<T>,
    q: &[T],
) -> Vec<Twist<T>> {
    model
        .loops
        .iter()
        .map(|factors| {
            let mut p = Transform::identity();
            for &f in factors {
                p = p.compose(&factor_transform(geo, q, f));
            }
            p.log()
        })
        .collect()
}

/// Largest absolute component of the raw residuals (radians and metres): what is reported.
pub fn residual_norm(model: &KinematicModel, geo: &Geometry<f64>, q: &[f64]) -> f64 {
    loop_residuals(model, geo, q)
        .iter()
        .flat_map(|r| r.to_vector().iter().copied().collect::<Vec<_>>())
        .fold(0.0, |a: f64, x| a.max(x.abs()))
}

/// Conditioned residual and its exact Jacobian with respect to the freedoms in `columns`.
pub fn residual_and_jacobian(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    columns: &[usize],
) -> (Vec<f64>, Mat<f64>) {
    let mut col_of = vec![usize::MAX; model.freedom_count()];
    for (c, &f) in columns.iter().enumerate() {
        col_of[f] = c;
    }
    let rows = 6 * model.loops.len();
    let mut jac = Mat::<f64>::zeros(rows, columns.len());
    let mut res = Vec::with_capacity(rows);
    let mut spatial: Vec<(usize, Twist<f64>)> = Vec::new();
    for (l, factors) in model.loops.iter().enumerate() {
        let mut p = Transform::identity();
        spatial.clear();
        for &f in factors {
            if col_of[f.freedom] != usize::MAX {
                spatial.push((
                    col_of[f.freedom],
                    p.act_twist(&geo.screws[f.freedom].scale(f.sign)),
                ));
            }
            p = p.compose(&factor_transform(geo, q, f));
        }
        let r = p.log();
        let dinv = dexp_inv(&r);
        res.extend(condition(&r, &model.center, model.length_scale));
        for (c, s) in &spatial {
            let mapped = Twist::from_vector(&(dinv * s.to_vector()));
            let e = condition(&mapped, &model.center, model.length_scale);
            for (i, x) in e.into_iter().enumerate() {
                jac[(6 * l + i, *c)] += x;
            }
        }
    }
    (res, jac)
}
