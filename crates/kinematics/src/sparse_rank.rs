//! The rank decision without a dense SVD: the smallest singular values of the loop-closure
//! matrix by shift-invert subspace iteration on the sparse normal equations.
//!
//! A sparse QR without column pivoting cannot reveal a rank, and the normal matrix of a
//! mechanism with mobility m is singular of nullity m, so neither factorisation alone decides
//! it. Instead: factor JᵀJ + μI once (μ = 1e-13 σ_max²: far above roundoff, far below any kept
//! σ² that matters), and iterate a block of b vectors with (JᵀJ + μI)⁻¹. Each iteration shrinks
//! the components along a singular direction σ by μ / (σ² + μ) relative to the null
//! directions, so after two or three iterations the block spans the null space and the
//! next-smallest directions. A Rayleigh–Ritz step on J itself (the SVD of the small matrix
//! J·V, every iteration) then gives the singular values on that span: the dropped ones are
//! |J v| for exact null-space candidates, the smallest kept one an upper bound on σ_(m+1)
//! (interlacing). The iteration stops as soon as the dropped count holds and the smallest kept
//! value has converged (its error extrapolated from the last changes, [`Watch`]); the block
//! starts at 2·[`GUARD`] and doubles when it holds fewer than [`GUARD`] kept values beside the
//! dropped ones or when the smallest kept value converges slowly. σ_max comes from Lanczos on
//! JᵀJ, to a residual of 1e-6 of σ_max² (σ_max to 5e-7).
//!
//! Long loops are cut into segments chained by running sums ([`crate::sparse`]), which keeps
//! the factorisation sparse. Two things make the factorised matrix JᵀJ + μI itself on the
//! freedoms, so that the iteration converges to J's singular vectors and not to a nearby
//! matrix's (measured: without them the smallest kept value of the 20-unit ring came out 7e-4
//! high):
//! - minimising over the running sums, a loop cut into s segments contributes |J_l x|²/s to
//!   the normal form; its columns are scaled by √s, which makes it |J_l x|²;
//! - the shift also lands on the running sums, which adds μ·O(‖J‖²/λ_min(EᵀE)²) to the
//!   freedoms' Schur complement (E the ±1 pattern of the sums); every column is scaled by
//!   α = 2⁻¹⁰ and the shift by α², which is the same system with the sums' shift α² smaller.
//!   The iteration then runs on the freedoms alone: their part of the solve with the sums'
//!   right-hand side zero is (JᵀJ + μI)⁻¹ applied to them.
//!
//! Where σ² of the smallest kept value is within [`RESOLVED`] times the shift (σ/σ_max below
//! 1e-5), the null vectors keep a part of its direction and the decision is reported as unsure
//! ([`SparseRank::resolution`]); `Mobility::at_reference` then asks the dense SVD.

use crate::closure::condition;
use crate::model::Factor;
use crate::sparse::{DIRECT_TERMS, SEGMENT_TERMS, SparseFailure, SparseStructure};
use faer::{Mat, Par};
use nalgebra::Vector3;
use screwkit_screw::Twist;

/// What the sparse rank decision found.
#[derive(Debug, Clone)]
pub struct SparseRank {
    /// The rank decided.
    pub rank: usize,
    /// Relative to σ_max: the Ritz singular values of the final block, increasing.
    pub smallest: Vec<f64>,
    /// σ/σ_max of the smallest kept singular value.
    pub smallest_kept: Option<f64>,
    /// σ/σ_max of the largest dropped one.
    pub largest_dropped: Option<f64>,
    /// Subspace iterations used in all.
    pub iterations: usize,
    /// σ/σ_max below which a kept value is not resolved from the null space: where σ² is
    /// within [`RESOLVED`] times the shift, the null vectors keep a part of its direction (the
    /// shift-invert separates them by μ/(σ² + μ) an iteration only) and their |J v| is no
    /// longer roundoff. A smallest kept value below it makes the decision unsure.
    pub resolution: f64,
    /// Whether the iteration settled (the dropped count held, the smallest kept value
    /// converged, and σ_max too). It may not when the smallest kept σ² is near or below the
    /// shift: the normal equations cannot separate it from the null space.
    pub settled: bool,
    /// The vectors in the final block.
    pub block: usize,
    /// Whether the null space filled the block when it could not widen any more
    /// ([`MAX_BLOCK_ENTRIES`]): the dropped count is then only a lower bound on the nullity,
    /// and the decision is not settled.
    pub full_block: bool,
}

/// A kept σ is resolved when σ² is at least this many times the shift (both relative to σ_max²):
/// with the first shift, σ/σ_max ≥ 1e-5.
const RESOLVED: f64 = 1e3;

/// The smallest shift (relative to σ_max²) the resolution is stated from: below it the
/// factorised matrix's roundoff, not the shift, sets how far null vectors are separated from a
/// small kept direction, and 1e-13 is well above that roundoff.
const RESOLUTION_SHIFT: f64 = 1e-13;

/// The block holds at most this many numbers (vectors × freedoms; with the solve's right-hand
/// sides and J·V about 40 bytes each, ≈ 160 MB): beyond it the block stops widening and the
/// iteration runs on to [`MAX_ITERATIONS`], unsettled if it does not settle. Small problems
/// may still widen to the whole space.
const MAX_BLOCK_ENTRIES: usize = 4_000_000;

/// Subspace iterations at most, over all block sizes.
const MAX_ITERATIONS: usize = 60;
/// The block keeps at least this many kept Ritz values beside the dropped ones: the smallest
/// kept one converges at the ratio of its σ² to that of the first direction outside the block,
/// so a few more directions make that ratio small even where kept values come in close pairs
/// (a ring's symmetric modes).
const GUARD: usize = 4;
/// Settled when the error left in the smallest kept Ritz value, extrapolated from its last
/// changes (geometric convergence: the last change times r/(1 − r), r the larger of the last
/// two ratios of successive changes), is below this, relatively. The value is reported relative
/// to σ_max, which Lanczos gives to 5e-7 ([`LANCZOS_RESIDUAL`]): settling it finer buys digits
/// the ratio does not have (at 1e-9 the 20-unit ring took seven iterations, at 1e-7 five, and
/// its smallest kept value moved by 4e-8 relatively).
const SETTLE: f64 = 1e-7;
/// A change below this relative to the value, plus [`NOISE`], is roundoff: settled whatever
/// the ratio (near convergence the changes are noise, and their ratio means nothing).
const ROUNDOFF: f64 = 1e-13;
/// The roundoff of a Ritz value in units of σ_max (~100 ε: the SVD of J·V is backward stable
/// with respect to J·V, whose norm is up to σ_max).
const NOISE: f64 = 1e-14;
/// A ratio of successive changes above this, while the changes are still above [`SLOW`] of the
/// value, is slow convergence (the smallest kept value has neighbours just outside the block):
/// the block widens.
const STAGNANT: f64 = 0.25;
/// See [`STAGNANT`].
const SLOW: f64 = 1e-6;

/// What the history of the smallest kept Ritz value says.
enum Verdict {
    Settled,
    Going,
    Stagnant,
}

/// The smallest kept Ritz value over the iterations since the dropped count last changed.
#[derive(Default)]
struct Watch {
    dropped: usize,
    values: Vec<f64>,
}

impl Watch {
    fn see(&mut self, dropped: usize, kept: Option<f64>) -> Verdict {
        if dropped != self.dropped {
            self.dropped = dropped;
            self.values.clear();
        }
        // Nothing kept in a block that is the whole space: every direction is dropped.
        let Some(s) = kept else {
            return Verdict::Settled;
        };
        self.values.push(s);
        let v = &self.values;
        let n = v.len();
        if n < 2 {
            return Verdict::Going;
        }
        let last = (v[n - 1] - v[n - 2]).abs();
        if last <= ROUNDOFF * s + NOISE {
            return Verdict::Settled;
        }
        // Two ratios of successive changes, and the larger one extrapolates: after one ratio
        // a fast component's change followed by a slow one's looks like fast convergence (the
        // 12-unit ring, whose smallest kept value has a neighbour 2.4e-4 above it, stopped
        // 1.8e-5 off on one ratio of 6e-4 that the next step did not repeat).
        if n < 4 {
            return Verdict::Going;
        }
        let ratio = last / (v[n - 2] - v[n - 3]).abs();
        let before = (v[n - 2] - v[n - 3]).abs() / (v[n - 3] - v[n - 4]).abs();
        let r = ratio.max(before);
        if r < 1.0 && last * r / (1.0 - r) <= SETTLE * s {
            Verdict::Settled
        } else if ratio > STAGNANT && last > SLOW * s {
            Verdict::Stagnant
        } else {
            Verdict::Going
        }
    }
}

/// The loop-closure matrix at the reference configuration (every joint variable zero), for
/// the sparse rank decision: its loops and term columns, with the freedoms' count.
pub struct ReferenceLoops<'a> {
    /// Every loop's factors ([`crate::model::KinematicModel::loops`]).
    pub loops: &'a [Vec<Factor>],
    /// The conditioned term columns, one per flat loop term ([`reference_columns`]).
    pub columns: &'a [[f64; 6]],
    /// All freedoms, those in no loop included.
    pub freedoms: usize,
}

/// Rank of the loop-closure matrix `j`, relative tolerance `tolerance`.
pub fn sparse_rank(
    j: &ReferenceLoops<'_>,
    tolerance: f64,
    par: Par,
) -> Result<SparseRank, SparseFailure> {
    sparse_rank_within(j, tolerance, par, MAX_BLOCK_ENTRIES)
}

/// [`sparse_rank`] with the block bounded to `max_block_entries` numbers (at least 4·[`GUARD`]
/// vectors): the tests reach the bound on small mechanisms.
fn sparse_rank_within(
    j: &ReferenceLoops<'_>,
    tolerance: f64,
    par: Par,
    max_block_entries: usize,
) -> Result<SparseRank, SparseFailure> {
    let n = j.freedoms;
    let mut in_loop = vec![false; n];
    for f in j.loops.iter().flatten() {
        in_loop[f.freedom] = true;
    }
    let unknowns: Vec<usize> = (0..n).filter(|&f| in_loop[f]).collect();
    if unknowns.is_empty() {
        return Ok(SparseRank {
            rank: 0,
            smallest: Vec::new(),
            smallest_kept: None,
            largest_dropped: None,
            iterations: 0,
            settled: true,
            resolution: 0.0,
            block: 0,
            full_block: false,
        });
    }
    let st = SparseStructure::from_loops(j.loops, n, &unknowns)?.with_par(par);
    let c = j.columns;
    let op = LoopOperator {
        st: &st,
        c,
        n,
        unknowns: &unknowns,
    };
    let (sigma_max, sigma_max_settled) = op.largest_singular_value();
    if !(sigma_max > 0.0 && sigma_max.is_finite()) {
        return Err(SparseFailure::Factorization(format!(
            "the loop-closure matrix has largest singular value {sigma_max}"
        )));
    }
    let scaled = segment_scaled(&st, c, AUX_SCALE);
    // The shift on the freedoms, relative to σ_max²; in the scaled system it is α² of that
    // (module doc). The smallest that factorises: the smaller it is, the fewer directions
    // share the null vectors' amplification, so the fewer iterations and the narrower the
    // block (a long ring has hundreds of modes with σ² below 1e-13 σ_max²: at 1e-13 the
    // 30 000-joint ring's block had to grow past 1 000 vectors and gigabytes to hold them; at
    // 1e-16 it settles in five iterations of eight). Roundoff in JᵀJ is ~1e-16 of its scale
    // (a few times more for the segmented loops, whose √s-scaled terms cancel on elimination),
    // so below 1e-13 the effective shift is the roundoff, not `relative`: the resolution
    // claimed is never finer than [`RESOLUTION_SHIFT`]'s.
    let mut factor = Err(SparseFailure::NotPositiveDefinite);
    let mut shift = 0.0;
    for relative in [1e-16, 1e-15, 1e-14, 1e-13, 1e-11, 1e-9] {
        shift = relative;
        factor = st.factor_shifted(&scaled, shift * (sigma_max * AUX_SCALE).powi(2));
        if factor.is_ok() {
            break;
        }
    }
    let factor = factor?;
    let nq = unknowns.len();
    let max_block = (max_block_entries / nq).max(4 * GUARD).min(nq);
    let mut full_block = false;
    let mut b = nq.min(2 * GUARD);
    let mut x = start_block(nq, 0, b);
    let mut watch = Watch::default();
    let mut ritz = Vec::new();
    let mut settled = false;
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        // (JᵀJ + μI)⁻¹ x: the freedom part of the solve with the running sums' right-hand
        // side zero (their Schur complement).
        let mut rhs = Mat::<f64>::zeros(st.unknowns, b);
        rhs.as_mut().subrows_mut(0, nq).copy_from(x.as_ref());
        factor.normal_solve_in_place(rhs.as_mut());
        x = orthonormal(&rhs.subrows(0, nq).to_owned(), par);
        ritz = op.ritz_values(&x, sigma_max, par);
        let dropped = ritz.iter().filter(|&&s| s <= tolerance).count();
        if dropped + GUARD > b && b == max_block && b < nq {
            // The null space (with its guard) fills a block that may not widen: more null
            // directions may lie outside it, so the count is not a decision.
            full_block = true;
            break;
        }
        let verdict = if dropped + GUARD > b && b < max_block {
            // Too few kept values in the block to see the smallest one converge.
            Verdict::Stagnant
        } else {
            watch.see(dropped, ritz.get(dropped).copied())
        };
        match verdict {
            Verdict::Settled => {
                settled = true;
                break;
            }
            Verdict::Stagnant if b < max_block => {
                // Widen the block with fresh start vectors (the converged part is kept): the
                // smallest kept value then converges at the ratio to a direction further out.
                let wider = (2 * b).max(dropped + 2 * GUARD).min(max_block);
                x = widen(&x, wider);
                b = wider;
                watch = Watch::default();
            }
            Verdict::Stagnant | Verdict::Going => {}
        }
    }
    let dropped = ritz.iter().filter(|&&s| s <= tolerance).count();
    Ok(SparseRank {
        rank: nq - dropped,
        smallest_kept: ritz.get(dropped).copied(),
        largest_dropped: dropped.checked_sub(1).map(|i| ritz[i]),
        smallest: ritz,
        iterations,
        settled: settled && sigma_max_settled,
        resolution: (RESOLVED * shift.max(RESOLUTION_SHIFT)).sqrt(),
        block: b,
        full_block,
    })
}

/// The conditioned term columns at the reference, one per flat loop term, from every
/// freedom's screw (`screws`) and the conditioning (`center`, `length_scale`): there every
/// factor's exponential is the identity, so [`crate::engine::evaluate`]'s products, logs and
/// dexp⁻¹ reduce to the signed screw itself, conditioned as [`crate::ConstraintMatrix`]
/// conditions it.
pub fn reference_columns(
    loops: &[Vec<Factor>],
    screws: &[Twist<f64>],
    center: &Vector3<f64>,
    length_scale: f64,
) -> Vec<[f64; 6]> {
    loops
        .iter()
        .flatten()
        .map(|f| condition(&screws[f.freedom], center, length_scale).map(|x| f.sign * x))
        .collect()
}

/// α: every term column is multiplied by it, so that the shift on the running sums is α² of
/// that on the freedoms (module doc). A power of two, so that the scaling adds no roundoff.
const AUX_SCALE: f64 = 1.0 / 1024.0;

/// The term columns times `alpha`, those of every segmented loop also times √(its segments):
/// the running sums then eliminate to exactly α²|J_l x|² per loop (module doc).
fn segment_scaled(st: &SparseStructure, c: &[[f64; 6]], alpha: f64) -> Vec<[f64; 6]> {
    let mut scaled = c.to_vec();
    for w in st.term_offset.windows(2) {
        let len = w[1] - w[0];
        let s = if len > DIRECT_TERMS {
            alpha * (len.div_ceil(SEGMENT_TERMS) as f64).sqrt()
        } else {
            alpha
        };
        for col in &mut scaled[w[0]..w[1]] {
            col.iter_mut().for_each(|v| *v *= s);
        }
    }
    scaled
}

/// Deterministic, well spread start vectors (a low-discrepancy sequence), columns `from..to`.
fn start_block(rows: usize, from: usize, to: usize) -> Mat<f64> {
    Mat::from_fn(rows, to - from, |i, j| {
        let j = j + from;
        let t = (i as f64 + 1.0) * 0.754_877_666 + (j as f64 + 1.0) * 0.569_840_291;
        (t.fract() - 0.5) + 1e-3 * ((i * 7 + j * 13) % 11) as f64
    })
}

/// `x` with fresh start columns appended up to `cols`.
fn widen(x: &Mat<f64>, cols: usize) -> Mat<f64> {
    let fresh = start_block(x.nrows(), x.ncols(), cols);
    Mat::from_fn(x.nrows(), cols, |i, j| {
        if j < x.ncols() {
            x[(i, j)]
        } else {
            fresh[(i, j - x.ncols())]
        }
    })
}

/// An orthonormal basis of the columns of `x` (thin QR).
fn orthonormal(x: &Mat<f64>, par: Par) -> Mat<f64> {
    crate::dense::HouseholderQr::new(x.as_ref(), par).thin_q(par)
}

/// The loop-closure matrix J (6 rows a loop, a column per freedom in a loop) as an operator.
struct LoopOperator<'a> {
    st: &'a SparseStructure,
    c: &'a [[f64; 6]],
    /// All freedoms (the length of the vectors `loop_apply` takes).
    n: usize,
    unknowns: &'a [usize],
}

/// Lanczos steps at most for σ_max.
const LANCZOS_STEPS: usize = 60;
/// σ_max² is settled when the largest Ritz pair's residual is below this, relatively: σ_max is
/// then known to 5e-7, inside the 1e-5 the reported ratios are stated to (a tighter residual
/// costs many more steps on long uniform chains, whose largest values cluster).
const LANCZOS_RESIDUAL: f64 = 1e-6;

impl LoopOperator<'_> {
    /// JᵀJ v for `v` over the unknowns.
    fn normal_apply(&self, v: &[f64], full: &mut [f64]) -> Vec<f64> {
        for (&f, x) in self.unknowns.iter().zip(v) {
            full[f] = *x;
        }
        let w = self.st.loop_apply(self.c, full);
        let back = self.st.loop_apply_transpose(self.c, &w, self.n);
        self.unknowns.iter().map(|&f| back[f]).collect()
    }

    /// σ_max of J by Lanczos on JᵀJ with full reorthogonalisation, until the residual of the
    /// largest Ritz pair is below [`LANCZOS_RESIDUAL`] of it (then σ_max is known to half that,
    /// relatively), and whether it got there in [`LANCZOS_STEPS`]. (Stopping when the Ritz
    /// value stops changing is not enough: on the latched TSDAM ring it paused 1e-6 short.)
    fn largest_singular_value(&self) -> (f64, bool) {
        let nq = self.unknowns.len();
        let mut full = vec![0.0; self.n];
        let mut v: Vec<f64> = (0..nq).map(|k| 1.0 + 0.1 * ((k * 7) % 5) as f64).collect();
        let norm = dot(&v, &v).sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        let mut basis: Vec<Vec<f64>> = Vec::new();
        let (mut alpha, mut beta) = (Vec::new(), Vec::new());
        let mut theta = 0.0;
        for _ in 0..LANCZOS_STEPS.min(nq) {
            let mut w = self.normal_apply(&v, &mut full);
            let a = dot(&w, &v);
            basis.push(v);
            alpha.push(a);
            // Full reorthogonalisation; a second pass only where the first cancelled more than
            // 1/√2 of the norm (Daniel–Gragg–Kaufman–Stewart: then twice is enough).
            let mut bnorm = dot(&w, &w).sqrt();
            for _ in 0..2 {
                let before = bnorm;
                for q in &basis {
                    let h = dot(&w, q);
                    w.iter_mut().zip(q).for_each(|(x, y)| *x -= h * y);
                }
                bnorm = dot(&w, &w).sqrt();
                if bnorm > std::f64::consts::FRAC_1_SQRT_2 * before {
                    break;
                }
            }
            theta = largest_tridiagonal_eigenvalue(&alpha, &beta);
            // The Ritz pair's residual |JᵀJ y − θ y| is β times the last component of T's
            // eigenvector: an eigenvalue lies within it of θ.
            let residual = bnorm * top_eigenvector_tail(&alpha, &beta, theta);
            if residual <= LANCZOS_RESIDUAL * theta {
                return (theta.max(0.0).sqrt(), true);
            }
            beta.push(bnorm);
            v = w.iter().map(|x| x / bnorm).collect();
        }
        (theta.max(0.0).sqrt(), false)
    }

    /// Singular values of J on the span of the orthonormal columns of `vq` (over the
    /// unknowns), relative to `sigma_max`, increasing.
    fn ritz_values(&self, vq: &Mat<f64>, sigma_max: f64, par: Par) -> Vec<f64> {
        let b = vq.ncols();
        let loops = self.st.term_offset.len() - 1;
        let mut w = Mat::<f64>::zeros(6 * loops, b);
        let mut v = vec![0.0; self.n];
        for j in 0..b {
            for (k, &f) in self.unknowns.iter().enumerate() {
                v[f] = vq[(k, j)];
            }
            for (l, row) in self.st.loop_apply(self.c, &v).iter().enumerate() {
                for (r, val) in row.iter().enumerate() {
                    w[(6 * l + r, j)] = *val;
                }
            }
        }
        let mut s: Vec<f64> = crate::dense::singular_values(w.as_ref(), par)
            .map(|s| s.into_iter().map(|x| x / sigma_max).collect())
            .unwrap_or_default();
        // A block wider than J is tall has b − rows more directions that J maps to zero.
        s.resize(b, 0.0);
        s.sort_by(f64::total_cmp);
        s
    }
}

/// a · b in eight running sums: one sum is a chain of dependent additions (strict floating
/// point keeps their order), which the Lanczos reorthogonalisation waited on.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    const LANES: usize = 8;
    let mut sums = [0.0; LANES];
    let (ca, cb) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..LANES {
            sums[k] += x[k] * y[k];
        }
    }
    sums.iter().sum::<f64>() + tail
}

/// |last component| of the unit eigenvector of the symmetric tridiagonal matrix (`alpha`,
/// `beta` as in [`largest_tridiagonal_eigenvalue`]) for its largest eigenvalue `top`: three
/// steps of inverse iteration shifted just above it, where T − sI is negative definite and the
/// tridiagonal elimination needs no pivoting.
fn top_eigenvector_tail(alpha: &[f64], beta: &[f64], top: f64) -> f64 {
    let k = alpha.len();
    let shift = top + 1e-13 * top.abs().max(1e-300);
    let off = |i: usize| if i < beta.len() { beta[i] } else { 0.0 };
    let mut y = vec![1.0; k];
    let (mut c, mut r) = (vec![0.0; k], vec![0.0; k]);
    for _ in 0..3 {
        for i in 0..k {
            let (e_prev, c_prev, r_prev) = if i > 0 {
                (off(i - 1), c[i - 1], r[i - 1])
            } else {
                (0.0, 0.0, 0.0)
            };
            let d = alpha[i] - shift - e_prev * c_prev;
            c[i] = if i + 1 < k { off(i) / d } else { 0.0 };
            r[i] = (y[i] - e_prev * r_prev) / d;
        }
        y[k - 1] = r[k - 1];
        for i in (0..k - 1).rev() {
            y[i] = r[i] - c[i] * y[i + 1];
        }
        let norm = dot(&y, &y).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return 1.0;
        }
        y.iter_mut().for_each(|x| *x /= norm);
    }
    y[k - 1].abs()
}

/// The largest eigenvalue of the symmetric tridiagonal matrix with diagonal `alpha` and
/// off-diagonal `beta` (one shorter, or equal when the last step's β is not yet known), by
/// bisection on Sturm counts inside the Gershgorin bound.
fn largest_tridiagonal_eigenvalue(alpha: &[f64], beta: &[f64]) -> f64 {
    let k = alpha.len();
    let off = |i: usize| {
        if i < beta.len() && i + 1 < k {
            beta[i].abs()
        } else {
            0.0
        }
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, a) in alpha.iter().enumerate() {
        let r = off(i) + if i > 0 { off(i - 1) } else { 0.0 };
        lo = lo.min(a - r);
        hi = hi.max(a + r);
    }
    // Eigenvalues above t: the count of negative pivots of T − t I.
    let above = |t: f64| -> usize {
        let mut count = 0;
        let mut d = 1.0;
        for (i, a) in alpha.iter().enumerate() {
            let b2 = if i > 0 { off(i - 1).powi(2) } else { 0.0 };
            d = a - t - if i > 0 { b2 / d } else { 0.0 };
            if d == 0.0 {
                d = -f64::EPSILON * (t.abs() + 1e-300);
            }
            if d < 0.0 {
                count += 1;
            }
        }
        k - count
    };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if above(mid) >= 1 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraint::conditioning;
    use crate::model::loop_factors;
    use crate::reference_joints::ReferenceJoints;
    use screwkit_graph::Topology;
    use screwkit_test_support::load_graph;

    fn decide(file: &str, params: &[&str], max_block_entries: usize) -> SparseRank {
        let m = load_graph(file, params);
        let t = Topology::new(&m);
        let joints = ReferenceJoints::evaluate(&m).unwrap();
        let (center, length_scale) = conditioning(&joints.points);
        let screws: Vec<_> = joints.twists.into_iter().flatten().collect();
        let loops = loop_factors(&m, &t);
        let columns = reference_columns(&loops, &screws, &center, length_scale);
        let reference = ReferenceLoops {
            loops: &loops,
            columns: &columns,
            freedoms: m.freedoms(),
        };
        sparse_rank_within(&reference, 1e-9, Par::Seq, max_block_entries).unwrap()
    }

    /// The flat A02 N-four-bar (N = 40) has first-order mobility N + 1 = 41 (the file's hand
    /// count: rank 2 per loop, 121 freedoms): the block widens to hold it; bounded to 16
    /// vectors it cannot, and says so instead of deciding a nullity of at most 16.
    #[test]
    fn a_null_space_larger_than_the_bounded_block_is_not_a_decision() {
        let params = ["n=40", "theta=0"];
        let free = decide("n-four-bar.toml", &params, MAX_BLOCK_ENTRIES);
        assert!(free.settled && !free.full_block, "{free:?}");
        assert_eq!(121 - free.rank, 41, "{free:?}");
        let bounded = decide("n-four-bar.toml", &params, 0);
        assert!(bounded.full_block && !bounded.settled, "{bounded:?}");
        assert_eq!(bounded.block, 4 * GUARD);
        assert!(121 - bounded.rank <= bounded.block);
    }
}
