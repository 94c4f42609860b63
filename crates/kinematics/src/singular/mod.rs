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
//!    m′ ≥ 3 by multi-start Gauss–Newton on the unit sphere (at least 32·m′ starts).
//! 3. **Components, tested jointly.** The real cone is split into components, each with its
//!    local dimension: at a zero x the cone is perturbed by ε = 1e-3 in 2m′ random directions
//!    normal to x, each perturbed point is returned to the cone by Gauss–Newton, and the
//!    independent chords are the directions that can be taken *together* with x
//!    (`cone::component_at`). This, not the linearisation {y : M_k x · y = 0}, is the cone's
//!    dimension: where the forms' gradients vanish along a line (A02 flat, the branch whose
//!    cells 1 … j−1 stay flat: every form x_(k−1)(x_k − x_(k−1)) of those cells has a double
//!    zero there) the linearisation is j-dimensional while the cone is that one line. A
//!    component on which every form vanishes is linear (one per subspace); the other zeros lie
//!    on curved components (e.g. a quadric cone: the vertex of a 2-D motion), gathered into one
//!    candidate; a zero where two linear components meet is theirs, not a component of its own.
//!    This is the kinematic tangent cone of Müller ("Local kinematic analysis of closed-loop
//!    linkages — mobility, singularities, and shakiness", J. Mech. Robot. 2016; "Higher-order
//!    analysis of kinematic singularities of lower pair linkages and mechanisms", Mech. Mach.
//!    Theory 2018), as López-Custodio and Dai use it for reconfigurable linkages: here its
//!    second-order part K², with the orders above left to the position solver (stage 4), which
//!    follows the complete closure equations.
//! 4. **Confirmation.** Each candidate's leading direction t (both senses, and up to two more
//!    of its directions one way) is followed by the position solver: a second-order predictor
//!    q + h t + h²/2 q̈ (J q̈ = −b(t), minimum norm), then Newton with the freedom that moves
//!    most along t held and every other freedom passive, then further steps along the tangent
//!    projected onto the new null space. A direction is confirmed when every step converges
//!    (conditioned residual at the solver tolerance, 1e-12) with a correction far below the
//!    step; the rank of J at the steps is the rank nearby. When the second-order test leaves
//!    no moving direction, the directions of K′ are probed the same way and their failures
//!    kept as evidence that nothing moves.
//! 5. **Dimension.** A branch's dimension is the smaller of its cone component's dimension and
//!    the local dimension at the point the probe reached. There, freedoms − rank − idle is the
//!    answer only if the rank has returned to its generic value; where it stays deficient (a
//!    non-reduced component: A02's flat cells carry their first-order flutter along the whole
//!    branch) that point is analysed like q, one level deep — its second-order cone and that
//!    cone's dimension along the followed tangent (`nearby`). The branch is `rank_deficient`
//!    when its first-order mobility nearby exceeds its dimension. So a curved tangent cone
//!    (five-bar fold) counts with its true dimension 2 and a non-reduced branch with 1.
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
//! decision to the stepping alone, and no third-order jet is formed (a direction killed only at
//! third order is refuted by the stepping, not by a form). For m′ ≥ 3 the search is by
//! sampling: a component whose basin no start reaches is missed, and all curved components are
//! reported as one branch (a lower bound on the branch count). A02 flat shows the limit: its
//! parallelogram motion and first fold have basins of measure about 2^−N, so from N = 8 cells the
//! default starts miss branches (docs/testing.md); the finite mobility stays right. The
//! dimension of a component by chords assumes ε is small against its curvature. A branch's
//! local dimension is decided one level deep: a point of a non-reduced branch whose own
//! second-order cone is degenerate is taken at that cone's dimension. Idle freedoms are taken to be exact symmetries (true of a
//! body between two spherical joints); a body that can spin alone only at this one
//! configuration is counted as idle too.
//!
//! Cost, A02 flat with N cells (m′ = N + 1 first-order motions, 3N + 1 freedoms): the forms are
//! m′² bias evaluations, the search 32·m′ Gauss–Newton runs on N forms in m′ unknowns (each
//! iteration an SVD of an (N + 1) × m′ matrix: O(N³)), then 2m′ projections per component and
//! N + 1 components, and per branch two probes and one nearby analysis (an SVD of the 6N × (3N + 1)
//! matrix): O(N⁴) in all, dominated for small N by the probes. Measured in docs/testing.md.

mod cone;
mod linalg;
mod local;
mod nearby;

use crate::closure::{condition, residual_norm};
use crate::error::KinematicsError;
use crate::lsq::LeastSquares;
use crate::mobility::DEFAULT_RANK_TOLERANCE;
use crate::model::{Geometry, KinematicModel};
use crate::motion::{body_twists, lie_bias};
use crate::position::SolverOptions;
use crate::solve::Kinematics;
use cone::{binary_cone, quadratic_forms, sampled_cone};
use faer::{Mat, Par};
use linalg::{canonical_sign, dot, identity, normalize, orthonormalize};
use local::{local, probe};
use nearby::nearby;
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
    /// (freedom label, component), freedoms in order.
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
    /// Newton iterations of the corrector.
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
    /// The corrector steps, in order.
    pub steps: Vec<StepRecord>,
    /// Every step converged close to its prediction.
    pub confirmed: bool,
    /// Why a step failed, when one did.
    pub failure: Option<String>,
    /// Cosine between the chord (last point − start) and the direction.
    pub chord_alignment: Option<f64>,
    /// The configuration reached and the tangent followed there (for the local dimension at
    /// the end of the probe; not serialised).
    #[serde(skip)]
    pub end: Vec<f64>,
    #[serde(skip)]
    /// The tangent followed there.
    pub end_tangent: Vec<f64>,
}

/// One real motion through the configuration (idle freedoms excluded).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Branch {
    /// Dimension of the branch, not counting idle freedoms: the smaller of its tangent-cone
    /// component's dimension here and the local dimension at its confirmation point (see the
    /// module documentation).
    pub dimension: usize,
    /// Dimension of the second-order tangent cone's component this branch was found on.
    pub cone_dimension: usize,
    /// Non-idle first-order mobility at the confirmation point: freedoms − rank nearby − idle.
    pub first_order_nearby: usize,
    /// The rank of J stays deficient along the branch: `first_order_nearby > dimension`, so
    /// the first-order mobility overstates the motion at every point of it (a non-reduced
    /// component, e.g. a stretched dyad carried along).
    pub rank_deficient: bool,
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
    /// The probes that confirmed it.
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
    /// Relative threshold of a nonzero form.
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
    /// Whether the configuration is singular: the finite mobility differs from the first-order
    /// one, or the rank of J changes nearby.
    pub singular: bool,
    /// Freedoms that move only one body (idle spins).
    pub idle_freedoms: usize,
    /// Distinct non-idle motions through the configuration.
    pub branches: usize,
    /// Rank of J here.
    pub rank_here: usize,
    /// The largest rank of J seen along the confirmed branches (None when nothing moves).
    pub rank_nearby: Option<usize>,
    /// What the second-order test saw.
    pub second_order: SecondOrder,
    /// Every branch, as `mobility` lists them (numbered from 1).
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

/// |(I − J J⁺) b(q̇)| / (scale · |q̇|²): how far the Lie-bracket bias of the rates `qd` is from
/// the range of J at q, relative. Zero (to roundoff) for every q̇ in the null space of J at a
/// regular configuration; of order 1 along a first-order motion that does not exist.
pub fn second_order_defect(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    qd: &[f64],
    rank_tolerance: f64,
    par: Par,
) -> Result<f64, KinematicsError> {
    let l = local(model, geo, q, rank_tolerance, par)?;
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
    let here = local(model, geo, q, opts.rank_tolerance, opts.solver.par)?;
    let rank_here = here.ls.rank;
    let null = here.ls.null_space();
    let first_order = null.len();
    let label = |v: &[f64]| tangent(model, v);

    // 1. Idle freedoms, and the non-idle first-order space K′.
    let idle = idle_subspace(
        model,
        &here.screws,
        &null,
        opts.rank_tolerance,
        opts.solver.par,
    )?;
    let kprime = non_idle(&null, &idle);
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
            dimension: mp,
        }]
    } else if mp == 1 {
        Vec::new()
    } else if mp == 2 {
        binary_cone(&forms)
    } else {
        sampled_cone(&forms, opts.samples, opts.solver.par)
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
        let mut lead: Option<Probe> = None;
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
                    if lead.is_none() {
                        lead = Some(p.clone());
                    }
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
        let (Some((rank_nearby, sigma)), Some(lead)) = (last, lead) else {
            refuted.extend(evidence);
            continue;
        };
        let near = nearby(model, geo, &lead, opts)?;
        let dimension = c.dimension.min(near.dimension);
        branch_list.push(Branch {
            dimension,
            cone_dimension: c.dimension,
            first_order_nearby: near.first_order,
            rank_deficient: near.first_order > dimension,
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
                    let near = nearby(model, geo, &p, opts)?;
                    branch_list.push(Branch {
                        dimension: near.dimension,
                        cone_dimension: mp,
                        first_order_nearby: near.first_order,
                        rank_deficient: near.first_order > near.dimension,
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
    branch_list.sort_by(branch_order);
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

/// The order branches are numbered in (`--branch K` takes the numbers, so they must not depend
/// on which sample of the cone search found a branch first): by the first freedom, in file
/// order, that moves along the leading tangent, then by that tangent's components, largest
/// first. A02 flat: the parallelogram motion (crank 0 turns) first, then cell 1, 2, … folding.
fn branch_order(a: &Branch, b: &Branch) -> std::cmp::Ordering {
    const MOVES: f64 = 1e-4;
    let lead = |x: &Branch| x.tangents.first().map(Tangent::values).unwrap_or_default();
    let (ta, tb) = (lead(a), lead(b));
    let first = |t: &[f64]| t.iter().position(|v| v.abs() > MOVES).unwrap_or(t.len());
    first(&ta).cmp(&first(&tb)).then_with(|| {
        ta.iter()
            .zip(&tb)
            .find(|(x, y)| (*x - *y).abs() > MOVES)
            .map_or(std::cmp::Ordering::Equal, |(x, y)| y.total_cmp(x))
    })
}

/// The first-order motions K split into the idle ones I and their orthogonal complement K′ in K
/// (orthonormal, joint rates).
pub(super) fn non_idle(null: &[Vec<f64>], idle: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut all = idle.to_vec();
    all.extend(null.iter().cloned());
    let spanned = orthonormalize(&all, 1e-6);
    spanned[idle.len()..].to_vec()
}

/// A candidate subspace of K′ (coordinates in the K′ basis), leading direction first.
pub(super) struct Candidate {
    pub(super) basis: Vec<Vec<f64>>,
    pub(super) degenerate: bool,
    /// The local dimension of the cone component (x's own direction included).
    pub(super) dimension: usize,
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
pub(super) fn idle_subspace(
    model: &KinematicModel,
    screws: &[screwkit_screw::Twist<f64>],
    null: &[Vec<f64>],
    tol: f64,
    par: Par,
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
        for y in LeastSquares::new(&m, tol, par)?.null_space() {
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
