//! The world constraint matrix at a configuration, and following a direction with the position solver.

use super::linalg::{dist, dot, normalize};
use super::{Probe, SingularOptions, StepRecord};
use crate::closure::{condition, residual_norm};
use crate::error::KinematicsError;
use crate::lsq::LeastSquares;
use crate::model::{Geometry, KinematicModel, body_poses, world_screws};
use crate::motion::lie_bias;
use crate::position::newton;
use faer::{Mat, Par};

/// The world constraint matrix at q with its factorisation.
pub(super) struct Local {
    pub(super) screws: Vec<screwkit_screw::Twist<f64>>,
    pub(super) j: Mat<f64>,
    pub(super) ls: LeastSquares,
    /// Largest squared column norm of J (the scale of the bias).
    pub(super) scale: f64,
}

pub(super) fn local(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    tol: f64,
    par: Par,
) -> Result<Local, KinematicsError> {
    let poses = body_poses(model, geo, q);
    let screws = world_screws(model, geo, &poses, q);
    // The conditioned world constraint matrix, every freedom a column (as in the velocity
    // problem with no inputs).
    let mut j = Mat::<f64>::zeros(6 * model.loops.len(), model.freedom_count());
    for (l, factors) in model.loops.iter().enumerate() {
        for f in factors {
            let e = condition(
                &screws[f.freedom].scale(f.sign),
                &model.center,
                model.length_scale,
            );
            for (i, x) in e.into_iter().enumerate() {
                j[(6 * l + i, f.freedom)] += x;
            }
        }
    }
    if (0..j.nrows()).any(|r| (0..j.ncols()).any(|c| !j[(r, c)].is_finite())) {
        return Err(KinematicsError::Svd {
            rows: j.nrows(),
            cols: j.ncols(),
        });
    }
    let ls = LeastSquares::new(&j, tol, par)?;
    let mut scale = 0.0f64;
    for c in 0..j.ncols() {
        let n2: f64 = (0..j.nrows()).map(|r| j[(r, c)].powi(2)).sum();
        scale = scale.max(n2);
    }
    Ok(Local {
        screws,
        j,
        ls,
        scale: if scale > 0.0 { scale } else { 1.0 },
    })
}

impl Local {
    /// (I − J J⁺) v: the part of a bias outside the range of J.
    pub(super) fn outside_range(&self, v: &[f64]) -> Vec<f64> {
        let x = self.ls.solve(v);
        v.iter()
            .enumerate()
            .map(|(i, vi)| {
                vi - x
                    .iter()
                    .enumerate()
                    .map(|(c, xc)| self.j[(i, c)] * xc)
                    .sum::<f64>()
            })
            .collect()
    }
}

/// Follow the unit direction `d` from q with the position solver.
pub(super) fn probe(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q0: &[f64],
    here: &Local,
    d: &[f64],
    opts: &SingularOptions,
) -> Probe {
    let n = q0.len();
    let held = (0..n)
        .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
        .expect("a mechanism with freedoms");
    let passive: Vec<usize> = (0..n).filter(|&f| f != held).collect();
    // Second-order predictor: J q̈ = −b(d), minimum norm.
    let bias = lie_bias(model, &here.screws, d);
    let minus: Vec<f64> = bias.iter().map(|b| -b).collect();
    let qdd = here.ls.solve(&minus);
    // The step is `opts.step` in conditioned units: prismatic displacements count in length
    // scales, so a watch mechanism and an antenna are probed alike.
    let conditioned: f64 = d
        .iter()
        .zip(&geo.screws)
        .map(|(x, s)| {
            let unit = if s.w.norm() > 0.5 {
                1.0
            } else {
                model.length_scale
            };
            (x / unit).powi(2)
        })
        .sum::<f64>()
        .sqrt();
    let h = opts.step / conditioned.max(1e-300);
    let mut q = q0.to_vec();
    let mut t = d.to_vec();
    let mut steps = Vec::new();
    let mut failure = None;
    for s in 0..opts.steps {
        let mut pred: Vec<f64> = q.iter().zip(&t).map(|(a, b)| a + h * b).collect();
        if s == 0 {
            for (p, a) in pred.iter_mut().zip(&qdd) {
                *p += 0.5 * h * h * a;
            }
        }
        let (qn, iterations) = match newton(model, geo, pred.clone(), &passive, &opts.solver) {
            Ok(r) => r,
            Err((_, f)) => {
                failure = Some(format!("step {}: {f}", s + 1));
                break;
            }
        };
        let correction = dist(&qn, &pred) / h;
        if correction > 0.25 {
            failure = Some(format!(
                "step {}: the corrector moved {correction:.2} step lengths from the prediction \
                 (onto another motion)",
                s + 1
            ));
            break;
        }
        let l = match local(model, geo, &qn, opts.rank_tolerance, opts.solver.par) {
            Ok(l) => l,
            Err(e) => {
                failure = Some(format!("step {}: {e}", s + 1));
                break;
            }
        };
        steps.push(StepRecord {
            distance: dist(&qn, q0),
            residual: residual_norm(model, geo, &qn),
            relative_correction: correction,
            iterations,
            rank: l.ls.rank,
            smallest_kept_sigma: l.ls.smallest_kept().unwrap_or(0.0),
        });
        // Continue along the old tangent projected onto the new null space.
        let mut next = vec![0.0; n];
        for k in l.ls.null_space() {
            let c = dot(&k, &t);
            for (a, b) in next.iter_mut().zip(&k) {
                *a += c * b;
            }
        }
        if next.iter().all(|x| x.abs() < 1e-300) {
            failure = Some(format!("step {}: no first-order motion left", s + 1));
            break;
        }
        t = normalize(&next);
        q = qn;
    }
    let confirmed = failure.is_none() && steps.len() == opts.steps;
    let chord_alignment = (!steps.is_empty()).then(|| {
        let chord: Vec<f64> = q.iter().zip(q0).map(|(a, b)| a - b).collect();
        dot(&normalize(&chord), d)
    });
    Probe {
        direction: d.to_vec(),
        held: model.freedoms[held].label.clone(),
        steps,
        confirmed,
        failure,
        chord_alignment,
        end: q,
        end_tangent: t,
    }
}
