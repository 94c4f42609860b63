//! The stiffness factorisation every solve uses, and the mechanism check that guards it.
//!
//! K is scaled symmetrically by its diagonal (Kₛ = S K S, S = diag(1/√Kᵢᵢ)) so translations
//! and rotations weigh alike and the eigenvalues of Kₛ are dimensionless with λ_max ≤ g, its
//! Gershgorin bound. A freedom with no stiffness at all (zero diagonal) is a motion by itself.
//! The rest is factorised by sparse Cholesky (faer), in an AMD ordering of the freedoms' groups
//! (a node's six, a link's releases) rather than of the freedoms themselves: the same kind of
//! fill for a graph 36 times smaller, which on a frame of a million freedoms was the larger part
//! of the factorisation's time. A singular K may still
//! factorise in floating point (a pivot of roundoff size), so every factorisation is probed:
//! inverse subspace iteration on Kₛ with Rayleigh–Ritz. Ritz values bound eigenvalues from
//! above, so a Ritz value below τ = [`NULL_TOLERANCE`]·g proves an eigenvalue below it; a null
//! space of roundoff size is found in two or three iterations because Kₛ⁻¹ amplifies it by
//! ~1/ε. The block grows until the count of such values is complete.

use crate::assembly::{DofMap, diagonal};
use crate::error::{Freedom, Motion, StructureError};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};
use faer::{Conj, Mat, MatMut, Par, Side};
use nalgebra::DMatrix;
use std::sync::Arc;

/// Eigenvalues of the diagonally scaled stiffness below this times its Gershgorin bound count
/// as zero: a mechanism. Roundoff leaves a true null vector near 1e-16; the smallest genuine
/// eigenvalues of slender frames of thousands of elements stay above 1e-12.
pub const NULL_TOLERANCE: f64 = 1e-12;
/// Shift that makes a singular Kₛ factorisable when Cholesky breaks down on it.
const BREAKDOWN_SHIFT: f64 = 1e-10;
const PROBE_ITERATIONS: usize = 30;
/// The probe stops after three iterations when its smallest Ritz value is this many times τ.
const CLEAR: f64 = 1e3;

/// A sparse Cholesky factor of a diagonally scaled stiffness on the free freedoms, with the
/// probe's estimate of its conditioning; solves K u = f.
pub struct Factor {
    llt: Cholesky,
    scale: Vec<f64>,
    /// Smallest Ritz value of Kₛ found by the probe, relative to the Gershgorin bound: an
    /// estimate of 1/cond(Kₛ).
    pub smallest_relative_eigenvalue: f64,
}

impl Factor {
    /// Factor a symmetric positive semi-definite matrix on the free freedoms of `map`; a
    /// singular one is refused with the motions it leaves. `par` drives the numeric
    /// factorisation and every later solve on the factor.
    pub fn new(
        a: &SparseColMat<usize, f64>,
        map: &DofMap,
        par: Par,
    ) -> Result<Self, StructureError> {
        let n = a.ncols();
        let d = diagonal(a);
        let zero: Vec<usize> = (0..n).filter(|&i| d[i].is_nan() || d[i] <= 0.0).collect();
        let scale: Vec<f64> = d
            .iter()
            .map(|&x| if x > 0.0 { 1.0 / x.sqrt() } else { 1.0 })
            .collect();
        let scaled = scaled_matrix(a, &scale, &zero, 0.0)?;
        let gershgorin = row_sums(&scaled).into_iter().fold(0.0, f64::max);
        let tau = NULL_TOLERANCE * gershgorin;
        let symbolic = Arc::new(grouped_symbolic(&scaled, map)?);
        let llt = Cholesky::new(symbolic.clone(), &scaled, par);
        let (null, smallest) = match &llt {
            Ok(f) => probe(f, &scaled, tau, n),
            Err(_) => {
                // Cholesky broke down: a null space of roundoff size with the wrong sign.
                let shifted = scaled_matrix(a, &scale, &zero, BREAKDOWN_SHIFT)?;
                let f = Cholesky::new(symbolic, &shifted, par).map_err(|e| {
                    StructureError::Numerical(format!(
                        "sparse Cholesky failed even with a shift of {BREAKDOWN_SHIFT:e}: {e:?}"
                    ))
                })?;
                let (null, s) = probe(&f, &scaled, tau, n);
                if null.is_empty() {
                    return Err(StructureError::Numerical(
                        "sparse Cholesky broke down on a matrix with no null space found: the stiffness is not positive semi-definite".into(),
                    ));
                }
                (null, s)
            }
        };
        if !zero.is_empty() || !null.is_empty() {
            let mut motions: Vec<Motion> = zero
                .iter()
                .map(|&i| Motion {
                    freedoms: vec![(map.names[i], 1.0)],
                })
                .collect();
            motions.extend(null.iter().map(|v| name_motion(v, map)));
            return Err(StructureError::Mechanism {
                count: motions.len(),
                motions,
            });
        }
        Ok(Factor {
            llt: llt.expect("a breakdown returned above"),
            scale,
            smallest_relative_eigenvalue: smallest / gershgorin,
        })
    }

    /// Solve A X = B for the columns of `b` in place.
    pub fn solve_in_place(&self, b: &mut DMatrix<f64>) {
        let (n, k) = b.shape();
        let mut m = Mat::from_fn(n, k, |i, j| b[(i, j)] * self.scale[i]);
        self.llt.solve_in_place(m.as_mut());
        for j in 0..k {
            for i in 0..n {
                b[(i, j)] = m[(i, j)] * self.scale[i];
            }
        }
    }
}

/// A numeric sparse Cholesky factor L Lᵀ on a shared symbolic factorisation.
struct Cholesky {
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Vec<f64>,
    par: Par,
}

impl Cholesky {
    /// Factor `a` (its lower triangle) on `symbolic`; fails when `a` is not numerically
    /// positive definite.
    fn new(
        symbolic: Arc<SymbolicCholesky<usize>>,
        a: &SparseColMat<usize, f64>,
        par: Par,
    ) -> Result<Self, String> {
        let mut values = vec![0.0; symbolic.len_val()];
        let mut mem = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| format!("{e:?}"))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|e| format!("{e:?}"))?;
        Ok(Cholesky {
            symbolic,
            values,
            par,
        })
    }

    /// Solve L Lᵀ X = B for the columns of `b` in place.
    fn solve_in_place(&self, b: MatMut<'_, f64>) {
        let par = self.par;
        let mut mem = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(b.ncols(), par));
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            b,
            par,
            MemStack::new(&mut mem),
        );
    }
}

/// The symbolic Cholesky factorisation of `a` in an AMD ordering of its freedoms' groups: the
/// six freedoms of a node, or the released motions of a link, are eliminated together. AMD runs
/// on the graph of the groups (each group a vertex, adjacent when any of their freedoms are) and
/// the order is expanded group by group.
fn grouped_symbolic(
    a: &SparseColMat<usize, f64>,
    map: &DofMap,
) -> Result<SymbolicCholesky<usize>, StructureError> {
    let n = a.ncols();
    let numerical =
        |what: &str, e: &dyn std::fmt::Debug| StructureError::Numerical(format!("{what}: {e:?}"));
    // Group of each free freedom, numbered by first appearance.
    let key = |f: &Freedom| match *f {
        Freedom::Node { node, .. } => 2 * node.0,
        Freedom::Link { link, .. } => 2 * link.0 + 1,
    };
    let keys = map.names[..n].iter().map(key).max().map_or(0, |k| k + 1);
    let mut group_of_key = vec![usize::MAX; keys];
    let mut group = Vec::with_capacity(n);
    let mut members: Vec<Vec<usize>> = Vec::new();
    for (i, f) in map.names[..n].iter().enumerate() {
        let k = key(f);
        if group_of_key[k] == usize::MAX {
            group_of_key[k] = members.len();
            members.push(Vec::new());
        }
        let g = group_of_key[k];
        group.push(g);
        members[g].push(i);
    }
    let groups = members.len();
    // The groups' adjacency, both triangles, each column sorted.
    let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let mut col_ptr = Vec::with_capacity(groups + 1);
    let mut rows = Vec::new();
    let mut mark = vec![usize::MAX; groups];
    col_ptr.push(0);
    for (g, m) in members.iter().enumerate() {
        let begin = rows.len();
        for &j in m {
            for &i in &ri[cp[j]..cp[j + 1]] {
                let h = group[i];
                if mark[h] != g {
                    mark[h] = g;
                    rows.push(h);
                }
            }
        }
        rows[begin..].sort_unstable();
        col_ptr.push(rows.len());
    }
    let pattern = SymbolicSparseColMat::new_checked(groups, groups, col_ptr, None, rows);
    let (mut fwd, mut inv) = (vec![0usize; groups], vec![0usize; groups]);
    let nnz = pattern.compute_nnz();
    let mut mem = MemBuffer::try_new(amd::order_scratch::<usize>(groups, nnz))
        .map_err(|e| numerical("AMD ordering", &e))?;
    amd::order(
        &mut fwd,
        &mut inv,
        pattern.as_ref(),
        amd::Control::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| numerical("AMD ordering", &e))?;
    // fwd[k] is the group eliminated k-th: its freedoms take the next positions.
    let mut order = Vec::with_capacity(n);
    for &g in &fwd {
        order.extend_from_slice(&members[g]);
    }
    let mut inverse = vec![0usize; n];
    for (k, &i) in order.iter().enumerate() {
        inverse[i] = k;
    }
    factorize_symbolic_cholesky(
        a.symbolic(),
        Side::Lower,
        SymmetricOrdering::Custom(PermRef::new_checked(&order, &inverse, n)),
        Default::default(),
    )
    .map_err(|e| numerical("symbolic Cholesky", &e))
}

/// S A S (+ shift·I), with unit diagonal at the zero-stiffness freedoms (decoupled: their rows
/// and columns are zero).
fn scaled_matrix(
    a: &SparseColMat<usize, f64>,
    s: &[f64],
    zero: &[usize],
    shift: f64,
) -> Result<SparseColMat<usize, f64>, StructureError> {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    if shift == 0.0 && zero.is_empty() {
        // The same pattern, values scaled.
        let mut val = v.to_vec();
        for j in 0..a.ncols() {
            for p in cp[j]..cp[j + 1] {
                val[p] *= s[ri[p]] * s[j];
            }
        }
        return Ok(SparseColMat::new(
            a.symbolic()
                .to_owned()
                .map_err(|e| StructureError::Numerical(format!("sparse assembly: {e:?}")))?,
            val,
        ));
    }
    let mut t = Vec::with_capacity(v.len() + s.len());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            t.push(Triplet::new(ri[p], j, v[p] * s[ri[p]] * s[j]));
        }
        t.push(Triplet::new(j, j, shift));
    }
    for &i in zero {
        t.push(Triplet::new(i, i, 1.0));
    }
    SparseColMat::try_new_from_triplets(a.nrows(), a.ncols(), &t)
        .map_err(|e| StructureError::Numerical(format!("sparse assembly: {e:?}")))
}

fn row_sums(a: &SparseColMat<usize, f64>) -> Vec<f64> {
    let mut r = vec![0.0; a.nrows()];
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            r[ri[p]] += v[p].abs();
        }
    }
    r
}

/// Deterministic pseudo-random starting vectors (splitmix64), so results do not vary by run.
pub fn start_vectors(n: usize, b: usize, seed: u64) -> DMatrix<f64> {
    let mut state = seed;
    DMatrix::from_fn(n, b, |_, _| {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

/// Inverse subspace iteration with the factor `f` of Kₛ (or of Kₛ + shift), Rayleigh–Ritz on
/// `k`. Returns the Ritz vectors with Ritz value below `tau` and the smallest Ritz value.
fn probe(f: &Cholesky, k: &SparseColMat<usize, f64>, tau: f64, n: usize) -> (Vec<Vec<f64>>, f64) {
    if n == 0 {
        return (Vec::new(), f64::INFINITY);
    }
    let mut b = n.min(4);
    let mut x = start_vectors(n, b, 1);
    let mut previous = (usize::MAX, f64::INFINITY);
    for iteration in 0..PROBE_ITERATIONS {
        let mut m = Mat::from_fn(n, b, |i, j| x[(i, j)]);
        f.solve_in_place(m.as_mut());
        let y = DMatrix::from_fn(n, b, |i, j| m[(i, j)]);
        let q = y.qr().q();
        let kq = block_matvec(k, &q);
        let h = q.transpose() * &kq;
        let h = (&h + h.transpose()) * 0.5;
        let eig = h.symmetric_eigen();
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &c| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[c]));
        let theta: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i]).collect();
        let w = DMatrix::from_fn(b, b, |i, j| eig.eigenvectors[(i, order[j])]);
        x = &q * w;
        let count = theta.iter().filter(|&&t| t < tau).count();
        if count == b && b < n {
            // All below τ: the null space may be larger than the block.
            let extra = b.min(n - b);
            let more = start_vectors(n, extra, b as u64 + 7);
            x = DMatrix::from_fn(n, b + extra, |i, j| {
                if j < b { x[(i, j)] } else { more[(i, j - b)] }
            });
            b += extra;
            previous = (usize::MAX, f64::INFINITY);
            continue;
        }
        // A null vector of roundoff size (≤ 1e-4 τ) gains a factor of at least 1e4 on every
        // other component per iteration: after three, the smallest Ritz value would be below
        // 2τ. One far above τ then proves there is none; what more iterations would refine is
        // only the estimate of the smallest eigenvalue (an upper bound).
        let clear = iteration >= 2 && count == 0 && theta[0] > CLEAR * tau;
        let settled = clear
            || count == previous.0
                && (count > 0 || (previous.1 - theta[0]).abs() <= 1e-2 * theta[0].abs());
        previous = (count, theta[0]);
        if settled {
            break;
        }
    }
    let count = previous.0.min(b);
    let null = (0..count)
        .map(|j| x.column(j).iter().copied().collect())
        .collect();
    (null, previous.1)
}

/// A X for the columns of X at once: one pass over A (a million-freedom stiffness is read once,
/// not once a column); each column's sums in the order of [`crate::assembly::matvec`].
fn block_matvec(a: &SparseColMat<usize, f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, b) = x.shape();
    let mut y = DMatrix::zeros(a.nrows(), b);
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let rows = a.nrows();
    let ys = y.as_mut_slice();
    let xs = x.as_slice();
    for j in 0..a.ncols().min(n) {
        for p in cp[j]..cp[j + 1] {
            let (r, w) = (ri[p], v[p]);
            for c in 0..b {
                ys[c * rows + r] += w * xs[c * n + j];
            }
        }
    }
    y
}

/// The freedoms that move in a null vector (scaled coordinates): the link freedoms (joints)
/// down to a tenth of the largest of them, then the node freedoms down to a tenth of the
/// largest of those, each group largest first. Joints come first because locking one is the
/// usual fix; node translations of a rigid link would otherwise hide them.
fn name_motion(v: &[f64], map: &DofMap) -> Motion {
    use crate::error::Freedom;
    let overall = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut freedoms = Vec::new();
    for links in [true, false] {
        let group: Vec<(Freedom, f64)> = v
            .iter()
            .enumerate()
            .map(|(i, x)| (map.names[i], *x))
            .filter(|(f, _)| matches!(f, Freedom::Link { .. }) == links)
            .collect();
        let big = group.iter().fold(0.0f64, |m, (_, x)| m.max(x.abs()));
        if big <= 1e-6 * overall {
            continue;
        }
        let mut kept: Vec<(Freedom, f64)> = group
            .into_iter()
            .filter(|(_, x)| x.abs() >= 0.1 * big)
            .collect();
        kept.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        freedoms.extend(kept);
    }
    Motion { freedoms }
}
