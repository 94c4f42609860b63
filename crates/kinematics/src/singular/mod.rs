//! Finite mobility and singular configurations: does the first-order motion really exist?
//!
//! At an assembled configuration q the world constraint matrix J (6·loops × freedoms, every
//! freedom passive) gives the first-order mobility m = freedoms − rank J, with null space K.
//! Where the rank is constant nearby the solution set is a manifold of dimension m and every
//! direction of K is a real motion. Where the rank drops it need not be: the mechanism may be
//! at a bifurcation (two motions cross) or locked (an isolated point of the configuration space
//! that is mobile only to first order). The analysis decides which, in three stages.
//!
//! 1. **Idle freedoms.** A motion in K in which every body but one keeps a zero twist moves
//!    nothing but that body (the spin of an RSSR coupler about the line through its sphere
//!    centres). Such a motion is a symmetry of the closure equations — it exists at every
//!    configuration and can be added to any other motion — so it is split off first:
//!    K = I ⊕ K′ with I the idle subspace and K′ its orthogonal complement in K;
//!    `idle_freedoms` = dim I (the count of `VelocityProblem::info` with no inputs).
//! 2. **Second-order test.** Along a real motion q(t) with q̇ ∈ K, differentiating the loop
//!    closure twice gives J q̈ + b(q̇) = 0 with the Lie-bracket bias
//!    b(q̇) = Σ_{i<j} [q̇_i S_i, q̇_j S_j] of every loop (product order). So b(q̇) must lie in the
//!    range of J: for every left-null vector u_k of J the quadratic form Q_k(x) = u_kᵀ b(K′x)
//!    must vanish (the u_k used are an orthonormal basis of the projected biases
//!    (I − J J⁺) b, the only left-null directions where a form can be nonzero). The real
//!    directions where all Q_k vanish form the second-order tangent cone. At a regular point
//!    every Q_k vanishes identically; at a bifurcation of two 1-D motions (m′ = 2) an indefinite
//!    form has two real root lines; a definite form has none and the point is isolated. For
//!    m′ = 2 the cone is found in closed form (eigen-decomposition of the binary forms), for
//!    m′ ≥ 3 by multi-start Gauss–Newton on the unit sphere, the zeros grouped into linear
//!    components (one per subspace) and one curved component (e.g. a quadric cone: the vertex
//!    of a 2-D motion).
//! 3. **Confirmation.** Each candidate's leading direction t (both senses, and up to two more
//!    of its directions one way) is followed by the position solver: a second-order predictor
//!    q + h t + h²/2 q̈ (J q̈ = −b(t), minimum norm), then Newton with the freedom that moves
//!    most along t held and every other freedom passive, then further steps along the tangent
//!    projected onto the new null space. A direction is confirmed when every step converges
//!    (conditioned residual at the solver tolerance, 1e-12) with a correction far below the
//!    step; the rank of J at the steps is the rank nearby. When the second-order test leaves
//!    no moving direction, the directions of K′ are probed the same way and their failures
//!    kept as evidence that nothing moves. A branch's dimension is its mobility at those steps,
//!    where it is regular (freedoms − rank nearby − idle), so a curved tangent cone counts with
//!    its true dimension.
//!
//! Definitions (consistent with the CLI contract): `finite` is the dimension of the real motion
//! through q — the largest dimension of a confirmed branch plus the idle freedoms, because an
//! idle spin is a real (if useless) motion. At a regular point it equals the first-order
//! mobility (RSSR: first order 2, finite 2, idle 1; four-bar: 1, 1, 0); the useful motion is
//! `finite − idle` ([`FiniteMobility::effective`]). `branches` counts the distinct non-idle
//! motions through q (1 at a regular mobile point, 2 at a crossing, 0 when nothing but idle
//! freedoms moves). `singular` = finite ≠ first order, or the rank of J along a branch nearby
//! differs from the rank here.
//!
//! Limits: the second-order test is necessary, not sufficient, for a direction; a form that is
//! degenerate along a candidate (a double root, flagged `second_order_degenerate`) leaves the
//! decision to the stepping alone. For m′ ≥ 3 the search is by sampling and all curved
//! components are reported as one branch (a lower bound on the branch count). Idle freedoms
//! are taken to be exact symmetries (true of a body between two spherical joints); a body that
//! can spin alone only at this one configuration is counted as idle too. A branch whose rank
//! stays deficient along it (a non-reduced component) would be reported with too large a
//! dimension.

use crate::closure::{condition, residual_norm};
use crate::error::KinematicsError;
use crate::lsq::LeastSquares;
use crate::mobility::DEFAULT_RANK_TOLERANCE;
use crate::model::{Geometry, KinematicModel, body_poses, world_screws};
use crate::motion::{body_twists, lie_bias};
use crate::position::{SolverOptions, newton};
use crate::solve::Kinematics;
use faer::Mat;
use screwkit_graph::{Mechanism, Topology};

/// Settings of the analysis.
#[derive(Debug, Clone, Copy)]
pub struct SingularOptions {
    /// Relative SVD threshold for every rank decision (σ / σ_max).
    pub rank_tolerance: f64,
    /// A second-order form counts as zero when all its entries are below this, relative to
    /// the largest squared column norm of J.
    pub form_tolerance: f64,
    /// Length of one confirmation step along a direction: radians for revolute freedoms,
    /// length scales (see [`KinematicModel::length_scale`]) for prismatic ones.
    pub step: f64,
    /// Confirmation steps along each direction.
    pub steps: usize,
    /// Random starts of the cone search when the non-idle first-order space has dimension ≥ 3.
    pub samples: usize,
    /// The position corrector's settings.
    pub solver: SolverOptions,
}

impl Default for SingularOptions {
    fn default() -> Self {
        Self {
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            form_tolerance: 1e-8,
            step: 2e-3,
            steps: 3,
            samples: 64,
            solver: SolverOptions::default(),
        }
    }
}

/// A joint-rate direction, component by freedom label.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Tangent {
    pub components: Vec<(String, f64)>,
}

impl Tangent {
    /// The component of freedom `label`.
    pub fn get(&self, label: &str) -> Option<f64> {
        self.components
            .iter()
            .find(|(l, _)| l == label)
            .map(|(_, x)| *x)
    }

    /// The raw vector in freedom order.
    pub fn values(&self) -> Vec<f64> {
        self.components.iter().map(|(_, x)| *x).collect()
    }
}

/// One corrector step of a confirmation probe.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StepRecord {
    /// Distance travelled from the analysed configuration (joint space).
    pub distance: f64,
    /// Largest raw loop-closure residual after the corrector (radians and metres).
    pub residual: f64,
    /// |corrected − predicted| over the step length.
    pub relative_correction: f64,
    pub iterations: usize,
    /// Rank of J at the corrected configuration.
    pub rank: usize,
    /// Smallest kept singular value of J there, relative to the largest.
    pub smallest_kept_sigma: f64,
}

/// Following one direction with the position solver.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Probe {
    /// The unit direction followed, in freedom order (sign included).
    pub direction: Vec<f64>,
    /// The freedom held at each corrector.
    pub held: String,
    pub steps: Vec<StepRecord>,
    /// Every step converged close to its prediction.
    pub confirmed: bool,
    /// Why a step failed, when one did.
    pub failure: Option<String>,
    /// Cosine between the chord (last point − start) and the direction.
    pub chord_alignment: Option<f64>,
}

/// One real motion through the configuration (idle freedoms excluded).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Branch {
    /// Dimension of the branch, not counting idle freedoms: its mobility at the confirmation
    /// steps (regular points of the branch) minus the idle freedoms.
    pub dimension: usize,
    /// Up to three confirmed directions (unit joint rates, largest component > 0): orthonormal
    /// directions of the tangent space of a smooth branch (its whole basis when its dimension
    /// is at most 3), or generators of a curved tangent cone (the vertex of a 2-D motion).
    pub tangents: Vec<Tangent>,
    /// Rank of J at the confirmation steps.
    pub rank_nearby: usize,
    /// The smallest kept σ/σ_max at the last step (how far the rank has "returned").
    pub smallest_kept_sigma_nearby: f64,
    /// The second-order forms are degenerate along this branch (the test alone did not decide).
    pub second_order_degenerate: bool,
    pub evidence: Vec<Probe>,
}

/// What the second-order test saw.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SecondOrder {
    /// Left-null vectors of J (6·loops − rank): the second-order conditions.
    pub forms: usize,
    /// Independent conditions that do not vanish identically on the non-idle first-order space.
    pub nonzero_forms: usize,
    /// Largest |(I − J J⁺) b| over the polarised basis pairs, relative to the largest squared
    /// column norm of J: about 1e-16 at a regular point, of order 1 at a singular one.
    pub largest_form: f64,
    pub tolerance: f64,
    /// Candidate directions (or subspaces) it proposed.
    pub candidates: usize,
}

/// The finite-mobility analysis of a mechanism at one assembled configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FiniteMobility {
    /// Freedoms − rank J: the instantaneous mobility.
    pub first_order: usize,
    /// Dimension of the real motion through the configuration, idle freedoms included.
    pub finite: usize,
    pub singular: bool,
    pub idle_freedoms: usize,
    /// Distinct non-idle motions through the configuration.
    pub branches: usize,
    pub rank_here: usize,
    /// The largest rank of J seen along the confirmed branches (None when nothing moves).
    pub rank_nearby: Option<usize>,
    pub second_order: SecondOrder,
    pub branch_list: Vec<Branch>,
    /// A basis of the idle motions.
    pub idle: Vec<Tangent>,
    /// Directions along which no motion was found (evidence of a lock).
    pub refuted: Vec<Probe>,
    /// Largest raw closure residual of the analysed configuration.
    pub residual: f64,
}

impl FiniteMobility {
    /// Mobility that moves more than one body: finite − idle.
    pub fn effective(&self) -> usize {
        self.finite - self.idle_freedoms
    }

    /// One line for a terminal.
    pub fn summary(&self) -> String {
        let idle = match self.idle_freedoms {
            0 => String::new(),
            1 => ", 1 idle freedom".to_string(),
            n => format!(", {n} idle freedoms"),
        };
        if !self.singular {
            return format!("{} (regular configuration{idle})", self.finite);
        }
        let nearby = self
            .rank_nearby
            .map_or_else(|| "no motion nearby".to_string(), |r| format!("{r} nearby"));
        let what = match self.branches {
            0 => "locked: no first-order motion is a real one".to_string(),
            1 => "one branch".to_string(),
            n => format!("{n} branches cross"),
        };
        format!(
            "{} (singular configuration: {what}; rank {} here, {nearby}{idle})",
            self.finite, self.rank_here
        )
    }
}

/// Finite mobility of a mechanism at its reference configuration (q = 0).
pub fn at_reference(
    m: &Mechanism,
    topology: &Topology,
    rank_tolerance: f64,
) -> Result<FiniteMobility, KinematicsError> {
    let model = KinematicModel::new(m, topology)?;
    let geo = Geometry::new(m, &m.param_values_f64())?;
    let q = vec![0.0; model.freedom_count()];
    let opts = SingularOptions {
        rank_tolerance,
        ..SingularOptions::default()
    };
    finite_mobility(&model, &geo, &q, &opts)
}

impl Kinematics {
    /// Finite mobility at an assembled configuration `q` (inputs are ignored: every freedom
    /// counts).
    pub fn finite_mobility(&self, q: &[f64]) -> Result<FiniteMobility, KinematicsError> {
        let opts = SingularOptions {
            solver: self.options,
            ..SingularOptions::default()
        };
        finite_mobility(&self.model, &self.geometry, q, &opts)
    }
}

/// The world constraint matrix at q with its factorisation.
struct Local {
    screws: Vec<screwkit_screw::Twist<f64>>,
    j: Mat<f64>,
    ls: LeastSquares,
    /// Largest squared column norm of J (the scale of the bias).
    scale: f64,
}

fn local(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    tol: f64,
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
    let ls = LeastSquares::new(&j, tol)?;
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
    fn outside_range(&self, v: &[f64]) -> Vec<f64> {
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

/// |(I − J J⁺) b(q̇)| / (scale · |q̇|²): how far the Lie-bracket bias of the rates `qd` is from
/// the range of J at q, relative. Zero (to roundoff) for every q̇ in the null space of J at a
/// regular configuration; of order 1 along a first-order motion that does not exist.
pub fn second_order_defect(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    qd: &[f64],
    rank_tolerance: f64,
) -> Result<f64, KinematicsError> {
    let l = local(model, geo, q, rank_tolerance)?;
    let r = l.outside_range(&lie_bias(model, &l.screws, qd));
    let q2: f64 = qd.iter().map(|v| v * v).sum();
    Ok(dot(&r, &r).sqrt() / (l.scale * q2.max(1e-300)))
}

/// The finite-mobility analysis at an assembled configuration `q`.
pub fn finite_mobility(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    opts: &SingularOptions,
) -> Result<FiniteMobility, KinematicsError> {
    crate::constraint::check_dense_model(model)?;
    let n = model.freedom_count();
    if q.len() != n {
        return Err(KinematicsError::BadInput(format!(
            "a configuration of `{}` has {n} joint values, not {}",
            model.name,
            q.len()
        )));
    }
    let residual = residual_norm(model, geo, q);
    let assembled = residual <= 1e-8 * model.length_scale.max(1.0);
    if !assembled {
        return Err(KinematicsError::BadInput(format!(
            "the configuration is not assembled (loop-closure residual {residual:.2e})"
        )));
    }
    let here = local(model, geo, q, opts.rank_tolerance)?;
    let rank_here = here.ls.rank;
    let null = here.ls.null_space();
    let first_order = null.len();
    let label = |v: &[f64]| tangent(model, v);

    // 1. Idle freedoms, and the non-idle first-order space K′.
    let idle = idle_subspace(model, &here.screws, &null, opts.rank_tolerance)?;
    let mut all = idle.clone();
    all.extend(null.iter().cloned());
    let spanned = orthonormalize(&all, 1e-6);
    let kprime: Vec<Vec<f64>> = spanned[idle.len()..].to_vec();
    let mp = kprime.len();

    // 2. Second-order forms on K′.
    let (all_forms, largest_form) = quadratic_forms(model, &here, &kprime, opts.form_tolerance);
    let forms: Vec<Vec<Vec<f64>>> = all_forms
        .into_iter()
        .filter(|m| m.iter().flatten().any(|x| x.abs() > opts.form_tolerance))
        .collect();
    let candidates: Vec<Candidate> = if mp == 0 {
        Vec::new()
    } else if forms.is_empty() {
        vec![Candidate {
            basis: identity(mp),
            degenerate: false,
        }]
    } else if mp == 1 {
        Vec::new()
    } else if mp == 2 {
        binary_cone(&forms)
    } else {
        sampled_cone(&forms, opts.samples)
    };
    let second_order = SecondOrder {
        forms: here.j.nrows() - rank_here,
        nonzero_forms: forms.len(),
        largest_form,
        tolerance: opts.form_tolerance,
        candidates: candidates.len(),
    };

    // 3. Confirmation by the position solver.
    let to_rates = |x: &[f64]| -> Vec<f64> {
        let mut v = vec![0.0; n];
        for (xi, k) in x.iter().zip(&kprime) {
            for (vf, kf) in v.iter_mut().zip(k) {
                *vf += xi * kf;
            }
        }
        normalize(&v)
    };
    let mut branch_list = Vec::new();
    let mut refuted = Vec::new();
    for c in &candidates {
        let mut tangents = Vec::new();
        let mut evidence = Vec::new();
        let mut last: Option<(usize, f64)> = None;
        // The leading direction both ways, up to two more one way: enough to see the rank
        // nearby without a solve per direction of a many-freedom mechanism.
        for (i, x) in c.basis.iter().take(3).enumerate() {
            let t = canonical_sign(&to_rates(x));
            let mut any = false;
            let senses: &[f64] = if i == 0 { &[1.0, -1.0] } else { &[1.0] };
            for &sign in senses {
                let d: Vec<f64> = t.iter().map(|v| sign * v).collect();
                let p = probe(model, geo, q, &here, &d, opts);
                if p.confirmed {
                    any = true;
                    if let Some(s) = p.steps.last() {
                        last = Some(match last {
                            Some((r, sig)) if r > s.rank => (r, sig),
                            Some((r, sig)) if r == s.rank => (r, sig.min(s.smallest_kept_sigma)),
                            _ => (s.rank, s.smallest_kept_sigma),
                        });
                    }
                }
                evidence.push(p);
            }
            if any {
                tangents.push(label(&t));
            }
        }
        let Some((rank_nearby, sigma)) = last else {
            refuted.extend(evidence);
            continue;
        };
        branch_list.push(Branch {
            dimension: branch_dimension(n, rank_nearby, idle.len()),
            tangents,
            rank_nearby,
            smallest_kept_sigma_nearby: sigma,
            second_order_degenerate: c.degenerate,
            evidence,
        });
    }
    if branch_list.is_empty() && !forms.is_empty() {
        // The second-order test left nothing (or nothing that moves): evidence that every
        // direction of K′ fails to continue.
        for k in &kprime {
            let t = canonical_sign(k);
            for sign in [1.0, -1.0] {
                let d: Vec<f64> = t.iter().map(|v| sign * v).collect();
                let p = probe(model, geo, q, &here, &d, opts);
                if p.confirmed && p.chord_alignment.is_some_and(|c| c > 0.99) {
                    // The test refused a direction that the solver follows: trust the solver.
                    let rank_nearby = p.steps.last().map_or(rank_here, |s| s.rank);
                    branch_list.push(Branch {
                        dimension: branch_dimension(n, rank_nearby, idle.len()),
                        tangents: vec![label(&t)],
                        rank_nearby,
                        smallest_kept_sigma_nearby: p
                            .steps
                            .last()
                            .map_or(0.0, |s| s.smallest_kept_sigma),
                        second_order_degenerate: true,
                        evidence: vec![p],
                    });
                } else {
                    refuted.push(p);
                }
            }
        }
    }
    let moving = branch_list.iter().map(|b| b.dimension).max().unwrap_or(0);
    let finite = idle.len() + moving;
    let rank_nearby = branch_list.iter().map(|b| b.rank_nearby).max();
    let rank_changes = branch_list.iter().any(|b| b.rank_nearby != rank_here);
    Ok(FiniteMobility {
        first_order,
        finite,
        singular: finite != first_order || rank_changes,
        idle_freedoms: idle.len(),
        branches: branch_list.len(),
        rank_here,
        rank_nearby,
        second_order,
        branch_list,
        idle: idle.iter().map(|v| label(&canonical_sign(v))).collect(),
        refuted,
        residual,
    })
}

/// The dimension of a branch: its mobility where it is regular (at the confirmation steps,
/// where the rank has returned to the branch's generic value), idle freedoms taken out.
fn branch_dimension(freedoms: usize, rank_nearby: usize, idle: usize) -> usize {
    freedoms.saturating_sub(rank_nearby).saturating_sub(idle)
}

/// A candidate subspace of K′ (coordinates in the K′ basis), leading direction first.
struct Candidate {
    basis: Vec<Vec<f64>>,
    degenerate: bool,
}

fn tangent(model: &KinematicModel, v: &[f64]) -> Tangent {
    Tangent {
        components: model
            .freedoms
            .iter()
            .zip(v)
            .map(|(f, &x)| (f.label.clone(), if x.abs() < 1e-14 { 0.0 } else { x }))
            .collect(),
    }
}

/// The motions of K that move exactly one body, as an orthonormal basis in joint rates.
fn idle_subspace(
    model: &KinematicModel,
    screws: &[screwkit_screw::Twist<f64>],
    null: &[Vec<f64>],
    tol: f64,
) -> Result<Vec<Vec<f64>>, KinematicsError> {
    let k = null.len();
    if k == 0 {
        return Ok(Vec::new());
    }
    let cond: Vec<Vec<[f64; 6]>> = null
        .iter()
        .map(|v| {
            body_twists(model, screws, v)
                .iter()
                .map(|t| condition(t, &model.center, model.length_scale))
                .collect()
        })
        .collect();
    let bodies = model.body_names.len();
    let moving = |b: usize| {
        cond.iter()
            .any(|v| v[b].iter().map(|x| x * x).sum::<f64>().sqrt() > 1e-9)
    };
    let mut found = Vec::new();
    for b in (0..bodies).filter(|&b| moving(b)) {
        let others: Vec<usize> = (0..bodies).filter(|&c| c != b && moving(c)).collect();
        let mut m = Mat::<f64>::zeros(6 * others.len(), k);
        for (r, &c) in others.iter().enumerate() {
            for (i, v) in cond.iter().enumerate() {
                for d in 0..6 {
                    m[(6 * r + d, i)] = v[c][d];
                }
            }
        }
        for y in LeastSquares::new(&m, tol)?.null_space() {
            let mut qd = vec![0.0; null[0].len()];
            for (yi, nv) in y.iter().zip(null) {
                for (q, x) in qd.iter_mut().zip(nv) {
                    *q += yi * x;
                }
            }
            found.push(qd);
        }
    }
    Ok(orthonormalize(&found, 1e-6))
}

/// Symmetric matrices M_k with Q_k(x) = w_kᵀ b(Σ x_a k_a) / scale, by polarisation of the
/// quadratic bias, and the largest |(I − J J⁺) b| / scale over the pairs (the second-order
/// defect). Rather than a basis of the whole left null space of J (6·loops − rank vectors, an
/// SVD of Jᵀ), the w_k are an orthonormal basis of the span of the projected biases
/// (I − J J⁺) b(k_a, k_c): the only left-null directions in which any form can be nonzero.
fn quadratic_forms(
    model: &KinematicModel,
    here: &Local,
    basis: &[Vec<f64>],
    form_tolerance: f64,
) -> (Vec<Vec<Vec<f64>>>, f64) {
    let m = basis.len();
    if m == 0 {
        return (Vec::new(), 0.0);
    }
    let bias = |v: &[f64]| here.outside_range(&lie_bias(model, &here.screws, v));
    let diag: Vec<Vec<f64>> = basis.iter().map(|k| bias(k)).collect();
    let mut pair = vec![vec![Vec::new(); m]; m];
    for a in 0..m {
        pair[a][a] = diag[a].clone();
        for c in a + 1..m {
            let sum: Vec<f64> = basis[a].iter().zip(&basis[c]).map(|(x, y)| x + y).collect();
            let bs = bias(&sum);
            let p: Vec<f64> = (0..bs.len())
                .map(|i| 0.5 * (bs[i] - diag[a][i] - diag[c][i]))
                .collect();
            pair[a][c] = p.clone();
            pair[c][a] = p;
        }
    }
    let largest = pair
        .iter()
        .flatten()
        .map(|p| dot(p, p).sqrt() / here.scale)
        .fold(0.0f64, f64::max);
    let significant: Vec<Vec<f64>> = pair
        .iter()
        .flatten()
        .filter(|p| dot(p, p).sqrt() > form_tolerance * here.scale)
        .cloned()
        .collect();
    let w = orthonormalize(&significant, 1e-8);
    let forms = w
        .iter()
        .map(|u| {
            (0..m)
                .map(|a| (0..m).map(|c| dot(u, &pair[a][c]) / here.scale).collect())
                .collect()
        })
        .collect();
    (forms, largest)
}

fn quad(m: &[Vec<f64>], x: &[f64]) -> f64 {
    m.iter()
        .zip(x)
        .map(|(row, xi)| xi * dot(row, x))
        .sum::<f64>()
}

fn mat_vec(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter().map(|row| dot(row, x)).collect()
}

fn form_size(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The real cone of binary quadratic forms (K′ of dimension 2), in closed form: the roots of
/// the largest form from its eigen-decomposition, kept where every other form vanishes too.
fn binary_cone(forms: &[Vec<Vec<f64>>]) -> Vec<Candidate> {
    let dominant = forms
        .iter()
        .max_by(|a, b| form_size(a).total_cmp(&form_size(b)))
        .expect("at least one nonzero form");
    let (a, b, c) = (dominant[0][0], dominant[0][1], dominant[1][1]);
    let mean = 0.5 * (a + c);
    let rad = (0.5 * (a - c)).hypot(b);
    let (l1, l2) = (mean + rad, mean - rad);
    let phi = 0.5 * (2.0 * b).atan2(a - c);
    let e1 = [phi.cos(), phi.sin()];
    let e2 = [-phi.sin(), phi.cos()];
    let big = l1.abs().max(l2.abs());
    let mut roots: Vec<(Vec<f64>, bool)> = Vec::new();
    if l1.abs() <= 1e-8 * big {
        roots.push((e1.to_vec(), true));
    } else if l2.abs() <= 1e-8 * big {
        roots.push((e2.to_vec(), true));
    } else if l1 * l2 < 0.0 {
        // Q = l1 y1² + l2 y2² = 0 at y1 : y2 = √(−l2) : ±√l1 (l1 > 0 > l2).
        let (s1, s2) = ((-l2).sqrt(), l1.sqrt());
        for sign in [1.0, -1.0] {
            let x = [
                s1 * e1[0] + sign * s2 * e2[0],
                s1 * e1[1] + sign * s2 * e2[1],
            ];
            roots.push((normalize(&x), false));
        }
    }
    let largest = forms.iter().map(|f| form_size(f)).fold(0.0, f64::max);
    roots
        .into_iter()
        .filter(|(x, _)| forms.iter().all(|f| quad(f, x).abs() <= 1e-6 * largest))
        .map(|(x, double)| {
            // Degenerate when no form has a nonzero gradient along the root.
            let flat = forms
                .iter()
                .all(|f| mat_vec(f, &x).iter().all(|g| g.abs() <= 1e-6 * largest));
            Candidate {
                basis: vec![x],
                degenerate: double && flat,
            }
        })
        .collect()
}

/// The real cone of quadratic forms on a space of dimension ≥ 3, by multi-start Gauss–Newton
/// on the unit sphere. A zero x whose linearised cone T = {y : M_k x · y = 0 ∀k} lies wholly in
/// the cone is a linear component (a smooth branch's tangent space), kept once per subspace;
/// the other zeros lie on curved components (e.g. a quadric cone, the tangent cone of a
/// 2-dimensional motion at its vertex) and are gathered into one candidate of up to three
/// well-spread generators.
fn sampled_cone(forms: &[Vec<Vec<f64>>], samples: usize) -> Vec<Candidate> {
    let m = forms[0].len();
    let largest = forms.iter().map(|f| form_size(f)).fold(0.0, f64::max);
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut starts: Vec<Vec<f64>> = identity(m);
    for _ in 0..samples {
        starts.push(normalize(&(0..m).map(|_| uniform()).collect::<Vec<_>>()));
    }
    let mut linear: Vec<Candidate> = Vec::new();
    let mut curved: Vec<(Vec<f64>, bool)> = Vec::new();
    for start in starts {
        let Some(x) = sphere_zero(forms, start, largest) else {
            continue;
        };
        if linear.iter().any(|c| in_span(&c.basis, &x))
            || curved.iter().any(|(y, _)| dot(y, &x).abs() > 1.0 - 1e-9)
        {
            continue;
        }
        let g = Mat::from_fn(forms.len(), m, |k, j| mat_vec(&forms[k], &x)[j]);
        let Ok(ls) = LeastSquares::new(&g, 1e-6) else {
            continue;
        };
        let flat = ls.rank == 0;
        let mut basis = vec![x.clone()];
        basis.extend(ls.null_space());
        let basis = orthonormalize(&basis, 1e-6);
        let on_subspace = basis.iter().enumerate().all(|(i, a)| {
            basis[i..].iter().all(|b| {
                let s: Vec<f64> = a.iter().zip(b).map(|(p, q)| p + q).collect();
                forms.iter().all(|f| {
                    quad(f, a).abs() <= 1e-6 * largest && quad(f, &s).abs() <= 1e-6 * largest
                })
            })
        });
        if on_subspace {
            linear.push(Candidate {
                basis,
                degenerate: false,
            });
        } else {
            curved.push((x, flat));
        }
    }
    if !curved.is_empty() {
        // Greedy spread: each next generator is the one least aligned with those chosen.
        let mut chosen = vec![curved[0].clone()];
        while chosen.len() < 3.min(curved.len()) {
            let next = curved
                .iter()
                .min_by(|a, b| {
                    let worst = |x: &Vec<f64>| {
                        chosen
                            .iter()
                            .map(|(c, _)| dot(c, x).abs())
                            .fold(0.0, f64::max)
                    };
                    worst(&a.0).total_cmp(&worst(&b.0))
                })
                .expect("non-empty")
                .clone();
            if chosen
                .iter()
                .any(|(c, _)| dot(c, &next.0).abs() > 1.0 - 1e-9)
            {
                break;
            }
            chosen.push(next);
        }
        linear.push(Candidate {
            degenerate: chosen.iter().all(|(_, flat)| *flat),
            basis: chosen.into_iter().map(|(x, _)| x).collect(),
        });
    }
    linear
}

/// Gauss–Newton for a common zero of the forms on the unit sphere.
fn sphere_zero(forms: &[Vec<Vec<f64>>], mut x: Vec<f64>, largest: f64) -> Option<Vec<f64>> {
    let m = x.len();
    for _ in 0..60 {
        let r: Vec<f64> = forms.iter().map(|f| quad(f, &x)).collect();
        if r.iter().all(|v| v.abs() <= 1e-12 * largest) {
            return Some(x);
        }
        let g = Mat::from_fn(forms.len() + 1, m, |k, j| {
            if k < forms.len() {
                2.0 * mat_vec(&forms[k], &x)[j]
            } else {
                x[j]
            }
        });
        let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        rhs.push(0.0);
        let step = LeastSquares::new(&g, 1e-12).ok()?.solve(&rhs);
        let moved: Vec<f64> = x.iter().zip(&step).map(|(a, d)| a + d).collect();
        x = normalize(&moved);
    }
    let ok = forms.iter().all(|f| quad(f, &x).abs() <= 1e-9 * largest);
    ok.then_some(x)
}

/// Follow the unit direction `d` from q with the position solver.
fn probe(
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
        let l = match local(model, geo, &qn, opts.rank_tolerance) {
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
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn normalize(v: &[f64]) -> Vec<f64> {
    let n = dot(v, v).sqrt();
    if n > 0.0 {
        v.iter().map(|x| x / n).collect()
    } else {
        v.to_vec()
    }
}

/// The sign that makes the largest component positive.
fn canonical_sign(v: &[f64]) -> Vec<f64> {
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(0.0);
    if big < 0.0 {
        v.iter().map(|x| -x).collect()
    } else {
        v.to_vec()
    }
}

fn identity(m: usize) -> Vec<Vec<f64>> {
    (0..m)
        .map(|i| (0..m).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

/// Modified Gram–Schmidt (twice), dropping vectors that are within `tol` of the span so far.
fn orthonormalize(vs: &[Vec<f64>], tol: f64) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for v in vs {
        let norm0 = dot(v, v).sqrt();
        if norm0 == 0.0 {
            continue;
        }
        let mut w = v.clone();
        for _ in 0..2 {
            for u in &out {
                let c = dot(u, &w);
                for (a, b) in w.iter_mut().zip(u) {
                    *a -= c * b;
                }
            }
        }
        if dot(&w, &w).sqrt() > tol * norm0 {
            out.push(normalize(&w));
        }
    }
    out
}

fn in_span(basis: &[Vec<f64>], x: &[f64]) -> bool {
    let mut w = x.to_vec();
    for u in basis {
        let c = dot(u, &w);
        for (a, b) in w.iter_mut().zip(u) {
            *a -= c * b;
        }
    }
    dot(&w, &w).sqrt() <= 1e-6
}
