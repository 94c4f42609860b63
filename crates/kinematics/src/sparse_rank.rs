//! The rank decision for mechanisms too large for a dense SVD: the smallest singular values of
//! the loop-closure matrix by shift-invert subspace iteration on the sparse normal equations.
//!
//! A sparse QR without column pivoting cannot reveal a rank, and the normal matrix of a
//! mechanism with mobility m is singular of nullity m, so neither factorisation alone decides
//! it. Instead: factor JᵀJ + μI once (μ = 1e-10 of the largest diagonal entry: far above
//! roundoff, far below any kept σ² that matters), and iterate a block of b vectors with
//! (JᵀJ + μI)⁻¹. Each iteration shrinks the components along a singular direction σ by
//! μ / (σ² + μ) relative to the null directions, so after a few iterations the block spans the
//! null space and the next-smallest directions. A Rayleigh–Ritz step on J itself (the SVD of
//! the small matrix J·V) then gives the singular values on that span: the dropped ones are
//! |J v| for exact null-space candidates, the smallest kept one an upper bound on σ_(m+1).
//! When every Ritz value of the block is dropped, the block doubles. σ_max comes from power
//! iteration. The auxiliary running sums of [`crate::sparse`] keep the factorisation sparse;
//! they are determined by the freedoms, so the null space is the same.

use crate::engine;
use crate::model::{Geometry, KinematicModel};
use crate::sparse::{SparseFailure, SparseStructure};
use faer::{Mat, Par};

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
    /// Whether the iteration settled (the dropped count and the smallest kept value stopped
    /// changing). It does not when the smallest kept σ² is below the shift (σ below ~1e-6): the
    /// normal equations cannot separate it from the null space, and the decision is unsure.
    pub settled: bool,
}

const MAX_ITERATIONS: usize = 60;
const CHECK_EVERY: usize = 4;

/// Rank of the loop-closure matrix of `model` at `q`, relative tolerance `tolerance`.
pub fn sparse_rank(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    tolerance: f64,
    par: Par,
) -> Result<SparseRank, SparseFailure> {
    let n = model.freedom_count();
    let mut in_loop = vec![false; n];
    for f in model.loops.iter().flatten() {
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
        });
    }
    let st = SparseStructure::new(model, &unknowns)?.with_par(par);
    let state = engine::evaluate(model, geo, q);
    let c = &state.columns;
    let sigma_max = largest_singular_value(&st, c, n, &unknowns);
    if !(sigma_max > 0.0 && sigma_max.is_finite()) {
        return Err(SparseFailure::Factorization(format!(
            "the loop-closure matrix has largest singular value {sigma_max}"
        )));
    }
    let diag_max = c
        .iter()
        .map(|x| x.iter().map(|v| v * v).sum::<f64>())
        .fold(1.0f64, f64::max);
    // The smallest shift that factorises: roundoff in JᵀJ is ~1e-16 of its scale, so 1e-13
    // normally does, and resolves kept singular values down to ~1e-6 in a few iterations.
    let mut factor = Err(SparseFailure::NotPositiveDefinite);
    for shift in [1e-13, 1e-11, 1e-9] {
        factor = st.factor_shifted(c, shift * diag_max);
        if factor.is_ok() {
            break;
        }
    }
    let factor = factor?;
    let nq = unknowns.len();
    let mut b = nq.min(8);
    let mut iterations = 0;
    loop {
        let mut x = Mat::from_fn(st.unknowns, b, |i, j| {
            // Deterministic, well spread start vectors (a low-discrepancy sequence).
            let t = (i as f64 + 1.0) * 0.754_877_666 + (j as f64 + 1.0) * 0.569_840_291;
            (t.fract() - 0.5) + 1e-3 * ((i * 7 + j * 13) % 11) as f64
        });
        let mut previous: Option<Vec<f64>> = None;
        let mut ritz = Vec::new();
        let mut settled = false;
        for it in 1..=MAX_ITERATIONS {
            iterations += 1;
            factor.normal_solve_in_place(x.as_mut());
            x = orthonormal(&x, par);
            if it % CHECK_EVERY != 0 {
                continue;
            }
            ritz = ritz_values(&st, c, n, &unknowns, &x, sigma_max, par);
            // Settled when the count of dropped values holds and the smallest kept one (the
            // margin reported) has converged to three digits; the rest of the block is not
            // needed.
            let count = |v: &[f64]| v.iter().filter(|&&s| s <= tolerance).count();
            let settled_now = previous.as_ref().is_some_and(|p: &Vec<f64>| {
                let k = count(&ritz);
                k == count(p)
                    && match (p.get(k), ritz.get(k)) {
                        (Some(a), Some(r)) => (a - r).abs() <= 1e-3 * r,
                        _ => true,
                    }
            });
            if settled_now {
                settled = true;
                break;
            }
            previous = Some(ritz.clone());
        }
        let dropped = ritz.iter().filter(|&&s| s <= tolerance).count();
        if dropped < b || b == nq {
            let rank = nq - dropped;
            let largest_dropped = dropped.checked_sub(1).map(|i| ritz[i]);
            let smallest_kept = ritz.get(dropped).copied();
            return Ok(SparseRank {
                rank,
                smallest: ritz,
                smallest_kept,
                largest_dropped,
                iterations,
                settled,
            });
        }
        b = (2 * b).min(nq);
    }
}

/// σ_max of J by power iteration on JᵀJ (converges from below; 30 steps give a few digits,
/// plenty for a relative threshold).
fn largest_singular_value(
    st: &SparseStructure,
    c: &[[f64; 6]],
    n: usize,
    unknowns: &[usize],
) -> f64 {
    let mut v = vec![0.0; n];
    for (k, &f) in unknowns.iter().enumerate() {
        v[f] = 1.0 + 0.1 * ((k * 7) % 5) as f64;
    }
    let mut sigma = 0.0;
    for _ in 0..30 {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            return 0.0;
        }
        v.iter_mut().for_each(|x| *x /= norm);
        let w = st.loop_apply(c, &v);
        sigma = w.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
        v = st.loop_apply_transpose(c, &w, n);
    }
    sigma
}

/// An orthonormal basis of the columns of `x` (thin QR).
fn orthonormal(x: &Mat<f64>, par: Par) -> Mat<f64> {
    crate::dense::HouseholderQr::new(x.as_ref(), par).thin_q(par)
}

/// Singular values of J on the span of the freedom parts of `x`, relative to `sigma_max`,
/// increasing.
fn ritz_values(
    st: &SparseStructure,
    c: &[[f64; 6]],
    n: usize,
    unknowns: &[usize],
    x: &Mat<f64>,
    sigma_max: f64,
    par: Par,
) -> Vec<f64> {
    let b = x.ncols();
    let vq = orthonormal(&Mat::from_fn(unknowns.len(), b, |i, j| x[(i, j)]), par);
    let loops = st.term_offset.len() - 1;
    let mut w = Mat::<f64>::zeros(6 * loops, b);
    for j in 0..b {
        let mut v = vec![0.0; n];
        for (k, &f) in unknowns.iter().enumerate() {
            v[f] = vq[(k, j)];
        }
        for (l, row) in st.loop_apply(c, &v).iter().enumerate() {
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
