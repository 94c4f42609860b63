//! A numeric factorisation that lives across time steps, with every buffer it needs.
//!
//! [`super::SparseFactor`] is made per solve: it allocates its values, its scratch and a copy
//! of the columns, and its solves allocate their right-hand sides. A time step factorises
//! once and solves a dozen times, at a size where those allocations and copies cost as much
//! as the arithmetic, so [`NumericFactor`] keeps them: a refactorisation overwrites the
//! values in place, and the solves work on caller-provided slices. On a simplicial factor
//! (faer's choice for these thin, loop-local patterns) it also factorises by itself, on a
//! layout made once ([`SimplicialPlan`]); faer keeps the ordering and the symbolic analysis,
//! and the supernodal case. Its solves are the plain
//! normal equations, one pair of triangular solves each, with no refinement of their own:
//! the callers (chord iterations, rate corrections) refine against the exact rows and measure
//! the result there, which is what makes the answer accurate.

use super::{Column, NONE, SparseFailure, SparseStructure, dot};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::LltRef;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};

/// The Cholesky factor of the normal matrix at one configuration, kept with the term columns
/// it was made from and the buffers its refactorisations and solves use.
pub struct NumericFactor {
    /// The normal matrix's lower triangle (the structure's pattern).
    values: Vec<f64>,
    /// The factor's values in faer's layout: the factor itself when it is supernodal, and the
    /// reference factorisation of the tests otherwise.
    l_values: Vec<f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
    /// The term columns of the last successful factorisation.
    pub columns: Vec<[f64; 6]>,
    /// Whether the factor (`ordered`, or `l_values` without a plan) holds a factorisation of
    /// `columns`.
    valid: bool,
    /// The simplicial factor's layout, for factorisations and solves without faer's per-call
    /// set-up (None for a supernodal factor, which faer factorises and solves).
    plan: Option<SimplicialPlan>,
    /// The permuted right-hand side of a solve.
    work: Vec<f64>,
    /// L's values in the plan's layout.
    ordered: Vec<f64>,
    /// The reciprocals of L's diagonal, in the plan's order.
    inverse_diagonal: Vec<f64>,
    /// The factorisation's dense row, zero between rows.
    row: Vec<f64>,
}

/// A simplicial factor's layout and its numeric factorisation on it, without faer's per-call
/// set-up: faer's symbolic analysis (fill-reducing ordering, L's pattern) is done once per
/// structure, but its numeric factorisation permutes the normal matrix and walks the
/// elimination tree for every row on every call, which at a time step's size costs as much as
/// the arithmetic. Both are fixed by the pattern, so they are laid out here once:
/// - L by columns, each column's rows ascending with the diagonal first;
/// - L by rows (the columns i < k with L_ki ≠ 0, ascending, and where L_ki is stored): the
///   up-looking factorisation computes row k from them, and ascending order is a topological
///   order of the elimination tree;
/// - the permuted upper triangle of the normal matrix, column by column, each entry naming
///   where its value is in the structure's lower triangle (unpermuted);
/// - the fill-reducing permutation (P N Pᵀ = L Lᵀ, row i of the permuted system being row
///   `forward[i]` of the original).
#[derive(Debug)]
struct SimplicialPlan {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    row_ptr: Vec<u32>,
    row_cols: Vec<u32>,
    row_slots: Vec<u32>,
    upper_ptr: Vec<u32>,
    upper_rows: Vec<u32>,
    upper_source: Vec<u32>,
    forward: Option<Vec<u32>>,
}

impl SimplicialPlan {
    fn of(s: &SparseStructure) -> Option<Self> {
        let faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(sym) = s.symbolic.raw()
        else {
            return None;
        };
        let n = s.unknowns;
        let (faer_ptr, faer_rows) = (sym.col_ptr(), sym.row_idx());
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(faer_rows.len());
        col_ptr.push(0u32);
        for j in 0..n {
            let rows = &faer_rows[faer_ptr[j] as usize..faer_ptr[j + 1] as usize];
            // Lower triangular with the diagonal stored: looked up, not assumed.
            if !rows.contains(&(j as u32)) || rows.iter().any(|&r| (r as usize) < j) {
                return None;
            }
            let start = row_idx.len();
            row_idx.extend_from_slice(rows);
            row_idx[start..].sort_unstable();
            col_ptr.push(row_idx.len() as u32);
        }
        // L by rows: the off-diagonal entries bucketed by row, visited by ascending column, so
        // each row's columns come out ascending.
        let (row_ptr, row_cols, row_slots) = bucket(
            n,
            (0..n).flat_map(|j| {
                let below = col_ptr[j] as usize + 1..col_ptr[j + 1] as usize;
                below
                    .clone()
                    .zip(&row_idx[below])
                    .map(move |(p, &r)| (r, j as u32, p as u32))
            }),
        );
        let forward = s.symbolic.perm().map(|p| p.arrays().0.to_vec());
        let mut inverse: Vec<u32> = (0..n as u32).collect();
        if let Some(f) = &forward {
            for (i, &o) in f.iter().enumerate() {
                inverse[o as usize] = i as u32;
            }
        }
        // The permuted upper triangle: entry (r ≥ c) of the structure's lower triangle is
        // (min, max) of its permuted indices.
        let (upper_ptr, upper_rows, upper_source) = bucket(
            n,
            (0..n).flat_map(|c| {
                let inverse = &inverse;
                (s.col_ptr[c] as usize..s.col_ptr[c + 1] as usize).map(move |e| {
                    let (pr, pc) = (inverse[s.row_idx[e] as usize], inverse[c]);
                    (pr.max(pc), pr.min(pc), e as u32)
                })
            }),
        );
        Some(Self {
            col_ptr,
            row_idx,
            row_ptr,
            row_cols,
            row_slots,
            upper_ptr,
            upper_rows,
            upper_source,
            forward,
        })
    }

    /// The up-looking Cholesky factorisation of the normal matrix (`a`, the structure's lower
    /// triangle) into `l` (this layout) and the reciprocals of its diagonal into `inverse`,
    /// with `x` a zeroed dense row (left zeroed). False on a pivot that is not positive (or
    /// not a number).
    fn factor(&self, a: &[f64], l: &mut [f64], inverse: &mut [f64], x: &mut [f64]) -> bool {
        let n = inverse.len();
        for k in 0..n {
            let upper = self.upper_ptr[k] as usize..self.upper_ptr[k + 1] as usize;
            for (&r, &e) in self.upper_rows[upper.clone()]
                .iter()
                .zip(&self.upper_source[upper])
            {
                x[r as usize] += a[e as usize];
            }
            let mut d = x[k];
            x[k] = 0.0;
            let row = self.row_ptr[k] as usize..self.row_ptr[k + 1] as usize;
            for (&i, &slot) in self.row_cols[row.clone()].iter().zip(&self.row_slots[row]) {
                let (i, slot) = (i as usize, slot as usize);
                let lki = x[i] * inverse[i];
                x[i] = 0.0;
                // Column i's entries above row k are the ones already computed.
                let above = self.col_ptr[i] as usize + 1..slot;
                for (&r, &v) in self.row_idx[above.clone()].iter().zip(&l[above]) {
                    x[r as usize] -= v * lki;
                }
                d -= lki * lki;
                l[slot] = lki;
            }
            // (NaN is not positive either.)
            if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                x.fill(0.0);
                return false;
            }
            let diagonal = d.sqrt();
            l[self.col_ptr[k] as usize] = diagonal;
            inverse[k] = diagonal.recip();
        }
        true
    }

    /// Solve L Lᵀ z = y in place (the permuted system), with `l` this layout's values and
    /// `inverse` the reciprocals of their diagonal (a multiplication where a division would
    /// stall each column's dependants). The backward sweep keeps two running sums.
    fn solve_in_place(&self, l: &[f64], inverse: &[f64], z: &mut [f64]) {
        let n = z.len();
        let below = |j: usize| self.col_ptr[j] as usize + 1..self.col_ptr[j + 1] as usize;
        for j in 0..n {
            let zj = z[j] * inverse[j];
            z[j] = zj;
            let b = below(j);
            for (&r, &v) in self.row_idx[b.clone()].iter().zip(&l[b]) {
                z[r as usize] -= v * zj;
            }
        }
        for j in (0..n).rev() {
            let b = below(j);
            let (rows, values) = (&self.row_idx[b.clone()], &l[b]);
            let (mut even, mut odd) = (z[j], 0.0);
            let (mut rs, mut vs) = (rows.chunks_exact(2), values.chunks_exact(2));
            for (r, v) in (&mut rs).zip(&mut vs) {
                even -= v[0] * z[r[0] as usize];
                odd -= v[1] * z[r[1] as usize];
            }
            if let ([r], [v]) = (rs.remainder(), vs.remainder()) {
                even -= v * z[*r as usize];
            }
            z[j] = (even + odd) * inverse[j];
        }
    }

    /// The smallest over the largest diagonal entry.
    fn pivot_ratio(&self, l: &[f64]) -> f64 {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for &p in &self.col_ptr[..self.col_ptr.len() - 1] {
            let d = l[p as usize].abs();
            lo = lo.min(d);
            hi = hi.max(d);
        }
        if hi > 0.0 { lo / hi } else { 0.0 }
    }
}

/// A stable counting sort of `(key, a, b)` items by key (keys below `n`): where each key's
/// items start (n + 1 offsets), and their `a` and `b` in the order they came.
fn bucket(
    n: usize,
    items: impl Iterator<Item = (u32, u32, u32)> + Clone,
) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let mut ptr = vec![0u32; n + 1];
    for (key, _, _) in items.clone() {
        ptr[key as usize + 1] += 1;
    }
    for k in 0..n {
        ptr[k + 1] += ptr[k];
    }
    let total = ptr[n] as usize;
    let (mut a, mut b) = (vec![0u32; total], vec![0u32; total]);
    let mut next: Vec<u32> = ptr[..n].to_vec();
    for (key, x, y) in items {
        let at = next[key as usize] as usize;
        (a[at], b[at]) = (x, y);
        next[key as usize] += 1;
    }
    (ptr, a, b)
}

impl std::fmt::Debug for NumericFactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NumericFactor")
            .field("entries", &self.values.len())
            .field("factor_entries", &self.l_values.len())
            .field("valid", &self.valid)
            .finish()
    }
}

impl SparseStructure {
    /// An empty reusable factorisation for this structure: every buffer allocated once.
    pub fn numeric_factor(&self) -> Result<NumericFactor, SparseFailure> {
        let factor_req = self
            .symbolic
            .factorize_numeric_llt_scratch::<f64>(self.par, Default::default());
        let solve_req = self.symbolic.solve_in_place_scratch::<f64>(1, self.par);
        Ok(NumericFactor {
            values: vec![0.0; self.row_idx.len()],
            l_values: vec![0.0; self.symbolic.len_val()],
            factor_scratch: MemBuffer::try_new(factor_req)
                .map_err(|e| SparseFailure::Factorization(format!("{e:?}")))?,
            solve_scratch: MemBuffer::try_new(solve_req)
                .map_err(|e| SparseFailure::Factorization(format!("{e:?}")))?,
            columns: vec![[0.0; 6]; *self.term_offset.last().unwrap_or(&0)],
            valid: false,
            plan: SimplicialPlan::of(self),
            work: vec![0.0; self.unknowns],
            ordered: vec![0.0; self.symbolic.len_val()],
            inverse_diagonal: vec![0.0; self.unknowns],
            row: vec![0.0; self.unknowns],
        })
    }

    /// Aᵀ b for block right-hand sides `b` with the term columns `c`, into `out` (unknowns).
    pub fn apply_transpose_into(&self, c: &[[f64; 6]], b: &[[f64; 6]], out: &mut [f64]) {
        out.fill(0.0);
        for (block, rb) in self.blocks.iter().zip(b) {
            for col in &self.columns[block.columns.clone()] {
                match *col {
                    Column::Term { term, unknown } => {
                        out[unknown as usize] += dot(&c[term as usize], rb);
                    }
                    Column::Aux {
                        unknown,
                        component,
                        sign,
                    } => out[unknown as usize] += sign * rb[component as usize],
                }
            }
        }
    }

    /// Block right-hand sides from loop-level vectors `per_loop` (on each loop's last block,
    /// zero on the others), into `out` (one per block). The known freedoms' columns are not
    /// subtracted: the callers fold them into `per_loop`.
    pub fn loop_rhs_into(&self, per_loop: &[[f64; 6]], out: &mut [[f64; 6]]) {
        for (block, o) in self.blocks.iter().zip(out.iter_mut()) {
            *o = if block.last {
                per_loop[block.loop_index]
            } else {
                [0.0; 6]
            };
        }
    }

    /// The unknown of each freedom (`u32::MAX` for a known one), for loops over terms.
    pub fn unknown_of_freedoms(&self) -> &[u32] {
        &self.unknown_of
    }

    /// Stored entries of the Cholesky factor L (fill included): the size a factorisation
    /// writes and a pair of triangular solves reads, for the step's flop bound.
    pub fn factor_entries(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Whether the factor is simplicial (column by column) rather than supernodal.
    pub fn simplicial(&self) -> bool {
        matches!(
            self.symbolic.raw(),
            faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(_)
        )
    }

    /// The value marking a known freedom in [`SparseStructure::unknown_of_freedoms`].
    pub const KNOWN: u32 = NONE;
}

impl NumericFactor {
    /// Factorise the normal matrix of the term columns `c` in place, taking `c` over as the
    /// factor's columns (the previous ones come back in `c`, for reuse as a buffer). On a
    /// non-positive pivot the factor is left invalid.
    pub fn refactor(
        &mut self,
        s: &SparseStructure,
        c: &mut Vec<[f64; 6]>,
    ) -> Result<(), SparseFailure> {
        std::mem::swap(&mut self.columns, c);
        self.valid = false;
        let c = &self.columns;
        self.values.fill(0.0);
        s.add_pair_products(c, &mut self.values);
        match &self.plan {
            Some(plan) => {
                let (l, inverse) = (&mut self.ordered, &mut self.inverse_diagonal);
                if !plan.factor(&self.values, l, inverse, &mut self.row) {
                    return Err(SparseFailure::NotPositiveDefinite);
                }
            }
            None => self.factor_by_faer(s)?,
        }
        self.valid = true;
        Ok(())
    }

    /// The smallest over the largest diagonal entry of L, for a simplicial factor (None for
    /// a supernodal one). The Cholesky pivots L_jj² of AᵀA lie between its extreme eigenvalues,
    /// so σ_min(A)/σ_max(A) is at most this ratio: a small one is a nearly dependent set of
    /// columns (an idle spin, a singular configuration) whose normal equations answer with
    /// roundoff amplified beyond use, never a false alarm on a well-conditioned system.
    pub fn pivot_ratio(&self) -> Option<f64> {
        self.plan
            .as_ref()
            .map(|plan| plan.pivot_ratio(&self.ordered))
    }

    /// Whether it holds a factorisation.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Forget the factorisation (the next step makes a new one).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// x = (AᵀA)⁻¹ Aᵀ b with A this factor's columns: one pair of triangular solves, in place
    /// of `x` (unknowns long, overwritten). `b` holds one right-hand side per block.
    pub fn normal_solve(&mut self, s: &SparseStructure, b: &[[f64; 6]], x: &mut [f64]) {
        debug_assert!(self.valid);
        s.apply_transpose_into(&self.columns, b, x);
        self.solve_normal_in_place(s, x);
    }

    /// Solve (AᵀA) x = y in place of `y` (unknowns long): on a simplicial factor by the two
    /// triangular sweeps over its columns directly (faer's general solve sets up a
    /// permutation and a temporary per call, which at this size costs as much as the
    /// sweeps), else by faer.
    pub fn solve_normal_in_place(&mut self, s: &SparseStructure, y: &mut [f64]) {
        let n = y.len();
        if let Some(plan) = &self.plan {
            match &plan.forward {
                Some(forward) => {
                    for (w, &f) in self.work.iter_mut().zip(forward) {
                        *w = y[f as usize];
                    }
                    plan.solve_in_place(&self.ordered, &self.inverse_diagonal, &mut self.work);
                    for (&w, &f) in self.work.iter().zip(forward) {
                        y[f as usize] = w;
                    }
                }
                None => plan.solve_in_place(&self.ordered, &self.inverse_diagonal, y),
            }
            return;
        }
        LltRef::new(&s.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(y, n, 1),
            s.par,
            MemStack::new(&mut self.solve_scratch),
        );
    }

    /// faer's numeric factorisation of the assembled normal matrix into `l_values`.
    fn factor_by_faer(&mut self, s: &SparseStructure) -> Result<(), SparseFailure> {
        let pattern = SymbolicSparseColMatRef::new_checked(
            s.unknowns, s.unknowns, &s.col_ptr, None, &s.row_idx,
        );
        s.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.l_values,
                SparseColMatRef::new(pattern, &self.values),
                Side::Lower,
                Default::default(),
                s.par,
                MemStack::new(&mut self.factor_scratch),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|_| SparseFailure::NotPositiveDefinite)
    }

    /// The same solve by faer alone, on faer's own factorisation of the same normal matrix:
    /// the reference for the plan's factorisation and sweeps, in tests.
    pub fn solve_normal_in_place_by_faer(&mut self, s: &SparseStructure, y: &mut [f64]) {
        let n = y.len();
        if self.plan.is_some() && self.factor_by_faer(s).is_err() {
            y.fill(f64::NAN);
            return;
        }
        LltRef::new(&s.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(y, n, 1),
            s.par,
            MemStack::new(&mut self.solve_scratch),
        );
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    /// The plan's factorisation is a Cholesky factor of the permuted normal matrix: on the
    /// ring (several blocks, auxiliary unknowns), L Lᵀ reproduces P N Pᵀ entry by entry to the
    /// backward error of Cholesky (a small multiple of n ε max|N|), L is lower triangular with a
    /// positive diagonal (so it is the factor, which is unique), and the solve agrees with
    /// nalgebra's dense Cholesky of N to the forward error κ(N) ε allows. A factor that misses
    /// one update (or one fill entry) fails the first check by orders of magnitude.
    #[test]
    fn the_plan_factorises_the_permuted_normal_matrix() {
        let (_, st, columns, _) = crate::sparse::tests::ring();
        let mut factor = st.numeric_factor().unwrap();
        factor.refactor(&st, &mut columns.clone()).unwrap();
        let plan = factor
            .plan
            .as_ref()
            .expect("the ring's factor is simplicial");
        let n = st.unknowns;
        let mut normal = DMatrix::<f64>::zeros(n, n);
        for c in 0..n {
            for e in st.col_ptr[c] as usize..st.col_ptr[c + 1] as usize {
                let r = st.row_idx[e] as usize;
                (normal[(r, c)], normal[(c, r)]) = (factor.values[e], factor.values[e]);
            }
        }
        let forward: Vec<usize> = match &plan.forward {
            Some(f) => f.iter().map(|&i| i as usize).collect(),
            None => (0..n).collect(),
        };
        let permuted = DMatrix::from_fn(n, n, |i, j| normal[(forward[i], forward[j])]);
        let mut l = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            let column = plan.col_ptr[j] as usize..plan.col_ptr[j + 1] as usize;
            assert_eq!(plan.row_idx[column.start] as usize, j, "diagonal first");
            assert!(factor.ordered[column.start] > 0.0);
            for p in column {
                let r = plan.row_idx[p] as usize;
                assert!(r >= j, "lower triangular");
                l[(r, j)] = factor.ordered[p];
            }
        }
        let scale = normal.amax();
        let backward = (&l * l.transpose() - &permuted).amax();
        let bound = 4.0 * n as f64 * f64::EPSILON * scale;
        assert!(backward <= bound, "|LLᵀ − PNPᵀ| = {backward:e} > {bound:e}");

        let eigen = normal.clone().symmetric_eigenvalues();
        let condition = eigen.max() / eigen.min();
        let mut next = screwkit_test_support::noise(11);
        let y: Vec<f64> = (0..n).map(|_| next()).collect();
        let mut x = y.clone();
        factor.solve_normal_in_place(&st, &mut x);
        let dense = normal
            .cholesky()
            .expect("positive definite")
            .solve(&nalgebra::DVector::from_vec(y));
        let size = dense.amax();
        let deviation = x
            .iter()
            .zip(dense.iter())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        // The usual bound carries a factor of n that is rarely attained: 16 κ(N) ε (κ(N) is
        // about 7e5 here, the deviation about 3e-12 relative).
        let allowed = 16.0 * f64::EPSILON * condition * size;
        assert!(
            deviation <= allowed,
            "solve deviates {deviation:e} (κ(N) = {condition:e}, allowed {allowed:e})"
        );
    }
}
