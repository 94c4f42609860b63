//! The wrench every joint carries while the mechanism moves: on the joint's second body, from
//! its first, world frame, reported at the joint's `at` point.
//!
//! Unknowns W_j, one wrench per joint; equations: each moving body's equilibrium
//! Σ_{j into b} W_j − Σ_{j out of b} W_j = W_b (the wrench [`super::DriveState`] says the body
//! needs), and for every freedom f of joint j, W_j · S_f = τ_f (zero for a passive freedom, the
//! drive force for an input: the reported wrench of a driven joint includes its drive).
//!
//! Solved through the loops, never as one dense system over all joints: the spanning tree
//! gives a particular solution W⁰ that balances every body (each tree joint carries the wrench
//! of the subtree beyond it, the cut joints nothing); a wrench y_l circulated round loop l
//! (added with the loop's sign at each of its joints) keeps every body balanced, and its power
//! on the freedoms is Cᵀ y with C the loop-closure matrix at this configuration. So the
//! freedom equations are Cᵀ y = τ − W⁰·S, a freedoms × 6·loops system, solved by the
//! truncated SVD (`LeastSquares`) at the rank tolerance of the mobility
//! ([`crate::DEFAULT_RANK_TOLERANCE`]), whose singular-value gap is reported.
//!
//! Its null space is the states of self-stress (one per redundant constraint, as in
//! [`crate::SelfStress`]): an overconstrained mechanism's rigid-body reactions are not unique.
//! Then the solution given is the one of least Σ_j |m_j|² + L²|f_j|² (moments about each
//! joint's own point, L the mechanism's length scale, so both terms are N·m), and a joint that
//! some state of self-stress loads is flagged `determinate: false`; the others are exact.

use super::{DriveState, DynamicsError};
use crate::closure::condition;
use crate::constraint::check_dense_size;
use crate::lsq::{LeastSquares, relative_residual};
use crate::mobility::DEFAULT_RANK_TOLERANCE;
use crate::model::{KinematicModel, world_screws};
use crate::motion::MotionState;
use crate::self_stress::CARRIED_THRESHOLD;
use crate::solve::Kinematics;
use faer::Mat;
use nalgebra::Vector3;
use screwkit_graph::JointId;
use screwkit_screw::{Transform, Twist, Wrench};

/// A consistent system leaves a relative residual at roundoff.
const BALANCE_TOLERANCE: f64 = 1e-7;

/// The wrench one joint transmits.
#[derive(Debug, Clone, PartialEq)]
pub struct Reaction {
    /// The joint's id.
    pub joint: String,
    /// The joint's `at` point in this configuration (world frame), where `moment` is taken.
    pub point: Vector3<f64>,
    /// On the second body, from the first (N).
    pub force: Vector3<f64>,
    /// About `point` (N·m).
    pub moment: Vector3<f64>,
    /// Whether the rigid-body equations fix this wrench (no state of self-stress loads it).
    pub determinate: bool,
}

/// Every joint's wrench, in file order, with the rank decision behind them.
#[derive(Debug, Clone, PartialEq)]
pub struct Reactions {
    /// One per joint.
    pub joints: Vec<Reaction>,
    /// Independent states of self-stress at this configuration (6·loops − rank).
    pub states: usize,
    /// Rank of the loop-closure matrix here.
    pub rank: usize,
    /// Relative threshold of the rank decision.
    pub tolerance: f64,
    /// σ/σ_max of the smallest singular value kept and the largest dropped: the gap.
    pub smallest_kept: Option<f64>,
    /// σ/σ_max of the largest singular value dropped (`None` at full rank).
    pub largest_dropped: Option<f64>,
    /// Relative residual of the freedom equations.
    pub residual: f64,
}

/// The joint wrenches at `state` with drive state `drive`; `joint_at` the joints' `at` points
/// at the reference configuration.
pub fn reactions(
    k: &Kinematics,
    joint_at: &[Vector3<f64>],
    state: &MotionState,
    drive: &DriveState,
) -> Result<Reactions, DynamicsError> {
    let mut cases = reactions_of_cases(k, joint_at, state, &[drive])?;
    Ok(cases.pop().expect("one case"))
}

/// The joint wrenches of several load cases at one configuration, in the order of `drives`:
/// the same motion with and without gravity, or motions of different speed through the same
/// configuration. The reactions depend on the configuration only through the loop-closure
/// matrix and the states of self-stress, so their two factorisations serve every case.
pub fn reactions_of_cases(
    k: &Kinematics,
    joint_at: &[Vector3<f64>],
    state: &MotionState,
    drives: &[&DriveState],
) -> Result<Vec<Reactions>, DynamicsError> {
    let model = &k.model;
    let (nf, nl, nj) = (
        model.freedom_count(),
        model.loops.len(),
        model.joint_ids.len(),
    );
    check_dense_size(nf, 6 * nl)?;
    let poses: Vec<Transform<f64>> = state.bodies.iter().map(|b| b.pose).collect();
    let screws = world_screws(model, &k.geometry, &poses, &state.q);
    let (c, l) = (model.center, model.length_scale);
    let ct = loop_power_matrix(model, &screws);
    let par = k.options.par;
    let lsq = LeastSquares::new(&ct, DEFAULT_RANK_TOLERANCE, par)?;

    // Loop wrenches back to world wrenches, and onto the joints with the loops' signs.
    let world = |y: &[f64], lp: usize| {
        let mc = Vector3::new(y[6 * lp], y[6 * lp + 1], y[6 * lp + 2]);
        let f = Vector3::new(y[6 * lp + 3], y[6 * lp + 4], y[6 * lp + 5]) / l;
        Wrench::new(f, mc + c.cross(&f))
    };
    let loop_joints: Vec<Vec<(JointId, f64)>> = (model.loops.iter())
        .map(|factors| {
            let mut js: Vec<(JointId, f64)> = Vec::new();
            for fac in factors {
                let j = model.freedoms[fac.freedom].joint;
                if !js.iter().any(|(x, _)| *x == j) {
                    js.push((j, fac.sign));
                }
            }
            js
        })
        .collect();
    let spread = |y: &[f64], out: &mut [Wrench<f64>]| {
        for (lp, js) in loop_joints.iter().enumerate() {
            let yl = world(y, lp);
            for &(j, s) in js {
                out[j] += yl.scale(s);
            }
        }
    };

    // Each joint's point now, on its second body; wrenches there as (m_p; L f).
    let points: Vec<Vector3<f64>> = (0..nj)
        .map(|j| poses[model.joint_bodies[j][1]].transform_point(&joint_at[j]))
        .collect();
    let local = |j: usize, w: &Wrench<f64>| {
        let m = w.m - points[j].cross(&w.f);
        [m.x, m.y, m.z, l * w.f.x, l * w.f.y, l * w.f.z]
    };

    // States of self-stress as joint wrenches; the least-norm member of each case's family.
    let null = lsq.null_space();
    let mut g = Mat::<f64>::zeros(6 * nj, null.len());
    for (s, n) in null.iter().enumerate() {
        let mut ws = vec![Wrench::<f64>::zero(); nj];
        spread(n, &mut ws);
        for (j, wj) in ws.iter().enumerate() {
            for (i, x) in local(j, wj).into_iter().enumerate() {
                g[(6 * j + i, s)] = x;
            }
        }
    }
    let loaded: Vec<f64> = (0..nj)
        .map(|j| {
            (0..null.len())
                .flat_map(|s| (0..6).map(move |i| (6 * j + i, s)))
                .map(|ix| g[ix] * g[ix])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let most = loaded.iter().fold(0.0f64, |a, &b| a.max(b));
    // G has full column rank (each loop's chord joint is in that loop only, so distinct loop
    // wrenches load the joints differently): a pivoted QR solves its least squares, at a
    // fraction of an SVD's cost.
    let g_qr = (!null.is_empty()).then(|| crate::dense::HouseholderQr::pivoted(g.as_ref(), par));

    let mut out = Vec::with_capacity(drives.len());
    for drive in drives {
        let mut tau = vec![0.0; nf];
        for (i, &f) in k.inputs.iter().enumerate() {
            tau[f] = drive.tau[i];
        }
        let mut w = tree_solution(model, &drive.wrenches);
        let mut rhs = vec![0.0; nf];
        let mut size = 0.0f64;
        for (f, fr) in model.freedoms.iter().enumerate() {
            let done = screws[f].pairing(&w[fr.joint]);
            rhs[f] = tau[f] - done;
            size += tau[f].abs() + done.abs();
        }
        let y = lsq.solve(&rhs);
        let residual = relative_residual(&ct, &y, &rhs, size.max(1e-300));
        if residual > BALANCE_TOLERANCE {
            return Err(DynamicsError::Unbalanced { residual });
        }
        spread(&y, &mut w);
        if let Some(qr) = &g_qr {
            let wp = Mat::<f64>::from_fn(6 * nj, 1, |r, _| local(r / 6, &w[r / 6])[r % 6]);
            let coef = qr.solve_lstsq(wp.as_ref(), par);
            for (s, n) in null.iter().enumerate() {
                let scaled: Vec<f64> = n.iter().map(|x| -x * coef[(s, 0)]).collect();
                spread(&scaled, &mut w);
            }
        }
        let joints = (0..nj)
            .map(|j| Reaction {
                joint: model.joint_ids[j].clone(),
                point: points[j],
                force: w[j].f,
                moment: w[j].m - points[j].cross(&w[j].f),
                determinate: loaded[j] <= CARRIED_THRESHOLD * most || most == 0.0,
            })
            .collect();
        out.push(Reactions {
            joints,
            states: null.len(),
            rank: lsq.rank,
            tolerance: DEFAULT_RANK_TOLERANCE,
            smallest_kept: lsq.smallest_kept(),
            largest_dropped: lsq.largest_dropped(),
            residual,
        });
    }
    Ok(out)
}

/// The spanning tree's particular solution: each tree joint carries the wrenches of the subtree
/// beyond it (signed for its second body), every cut joint nothing.
fn tree_solution(model: &KinematicModel, wrenches: &[Wrench<f64>]) -> Vec<Wrench<f64>> {
    let mut carried = wrenches.to_vec();
    let mut w = vec![Wrench::<f64>::zero(); model.joint_ids.len()];
    for &b in model.tree_order[1..].iter().rev() {
        let (joint, parent) = model.parent[b].expect("tree parent");
        let sub = carried[b];
        w[joint] = if model.joint_bodies[joint][1] == b {
            sub
        } else {
            -sub
        };
        carried[parent] += sub;
    }
    w
}

/// Cᵀ: the power of loop wrenches on the freedoms, freedoms × 6·loops, in conditioned
/// coordinates (twists (ω; v_c/L), wrenches (m_c; L f), so that the pairing is kept).
fn loop_power_matrix(model: &KinematicModel, screws: &[Twist<f64>]) -> Mat<f64> {
    let (c, l) = (model.center, model.length_scale);
    let mut ct = Mat::<f64>::zeros(model.freedom_count(), 6 * model.loops.len());
    for (lp, factors) in model.loops.iter().enumerate() {
        for fac in factors {
            let e = condition(&screws[fac.freedom].scale(fac.sign), &c, l);
            for (i, x) in e.into_iter().enumerate() {
                ct[(fac.freedom, 6 * lp + i)] += x;
            }
        }
    }
    ct
}
