//! The local dimension of a branch at a point of it away from the analysed configuration.
//!
//! Freedoms − rank there is the branch's dimension only where the rank has returned to its
//! generic value. Along a non-reduced component it has not: A02 flat, on the branch where cell j
//! folds, cells 1 … j−1 stay flat and every one of their stretched dyads keeps a first-order
//! flutter, so the first-order mobility there is j while the motion is a curve. So the point the
//! probe reached is analysed like the configuration itself, one level deep: its second-order
//! cone, and the cone's local dimension along the direction the probe was following.

use super::cone::{component_at, form_size, quadratic_forms, sphere_zero};
use super::linalg::{Rng, dot, normalize};
use super::local::local;
use super::{Probe, SingularOptions, idle_subspace, non_idle};
use crate::error::KinematicsError;
use crate::model::{Geometry, KinematicModel};

/// What the branch looks like at the end of a confirmed probe.
pub(super) struct Nearby {
    /// Non-idle first-order mobility there.
    pub(super) first_order: usize,
    /// Local dimension of the motion there (non-idle), at most `first_order`.
    pub(super) dimension: usize,
}

/// The local dimension at the end of the confirmed probe `p`.
pub(super) fn nearby(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    p: &Probe,
    opts: &SingularOptions,
) -> Result<Nearby, KinematicsError> {
    let here = local(model, geo, &p.end, opts.rank_tolerance, opts.solver.par)?;
    let null = here.ls.null_space();
    let idle = idle_subspace(
        model,
        &here.screws,
        &null,
        opts.rank_tolerance,
        opts.solver.par,
    )?;
    let kprime = non_idle(&null, &idle);
    let m = kprime.len();
    // The probe moved, so the motion there is at least one-dimensional.
    if m <= 1 {
        return Ok(Nearby {
            first_order: m,
            dimension: 1,
        });
    }
    let (all, _) = quadratic_forms(model, &here, &kprime, opts.form_tolerance);
    let forms: Vec<Vec<Vec<f64>>> = all
        .into_iter()
        .filter(|f| f.iter().flatten().any(|x| x.abs() > opts.form_tolerance))
        .collect();
    if forms.is_empty() {
        // Regular to second order: every first-order motion there is taken to be real.
        return Ok(Nearby {
            first_order: m,
            dimension: m,
        });
    }
    let largest = forms.iter().map(|f| form_size(f)).fold(0.0, f64::max);
    let x = normalize(
        &kprime
            .iter()
            .map(|k| dot(k, &p.end_tangent))
            .collect::<Vec<_>>(),
    );
    // The followed tangent is a zero of the cone there up to the step's curvature error.
    let x = sphere_zero(&forms, x.clone(), largest, opts.solver.par).unwrap_or(x);
    let c = component_at(&forms, &x, largest, &mut Rng::new(), opts.solver.par);
    Ok(Nearby {
        first_order: m,
        dimension: c.dimension.clamp(1, m),
    })
}
