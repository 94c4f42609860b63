//! A numeric factorisation that lives across time steps, with every buffer it needs.
//!
//! [`super::SparseFactor`] is made per solve: it allocates its values, its scratch and a copy
//! of the columns, and its solves allocate their right-hand sides. A time step factorises
//! once and solves a dozen times, at a size where those allocations and copies cost as much
//! as the arithmetic, so [`NumericFactor`] keeps them: a refactorisation overwrites the
//! values in place, and the solves work on caller-provided slices. Its solves are the plain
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
    /// The factor's values on the structure's symbolic analysis.
    l_values: Vec<f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
    /// The term columns of the last successful factorisation.
    pub columns: Vec<[f64; 6]>,
    /// Whether `l_values` hold a factorisation of `columns`.
    valid: bool,
    /// The simplicial factor's layout, for solves without faer's per-call set-up.
    plan: Option<SimplicialPlan>,
    /// The permuted right-hand side of a solve.
    work: Vec<f64>,
    /// L's values in the plan's order (diagonal first in each column).
    ordered: Vec<f64>,
}

/// Where a simplicial factor's entries are: L's columns in faer's layout, reordered so that
/// each column's diagonal entry comes first (`order` maps the reordered entries to faer's),
/// and the fill-reducing permutation (P N Pᵀ = L Lᵀ, row i of the permuted system being row
/// `forward[i]` of the original).
#[derive(Debug)]
struct SimplicialPlan {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    /// For each entry of the reordered layout, its index in faer's values.
    order: Vec<u32>,
    forward: Option<Vec<u32>>,
}

impl SimplicialPlan {
    fn of(s: &SparseStructure) -> Option<Self> {
        let faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(sym) = s.symbolic.raw()
        else {
            return None;
        };
        let (col_ptr, rows) = (sym.col_ptr(), sym.row_idx());
        let mut row_idx = Vec::with_capacity(rows.len());
        let mut order = Vec::with_capacity(rows.len());
        for j in 0..s.unknowns {
            let column = col_ptr[j] as usize..col_ptr[j + 1] as usize;
            // Lower triangular: the diagonal is stored and every other row is below it.
            let at = column.clone().find(|&k| rows[k] as usize == j)?;
            if column.clone().any(|k| (rows[k] as usize) < j) {
                return None;
            }
            order.push(at as u32);
            row_idx.push(j as u32);
            for k in column.filter(|&k| k != at) {
                order.push(k as u32);
                row_idx.push(rows[k]);
            }
        }
        let forward = s.symbolic.perm().map(|p| p.arrays().0.to_vec());
        Some(Self {
            col_ptr: col_ptr.to_vec(),
            row_idx,
            order,
            forward,
        })
    }

    /// Solve L Lᵀ z = y in place (the permuted system), with `l` the reordered values.
    fn solve_in_place(&self, l: &[f64], z: &mut [f64]) {
        let n = z.len();
        let column = |j: usize| self.col_ptr[j] as usize..self.col_ptr[j + 1] as usize;
        for j in 0..n {
            let c = column(j);
            let zj = z[j] / l[c.start];
            z[j] = zj;
            let below = c.start + 1..c.end;
            for (&r, &v) in self.row_idx[below.clone()].iter().zip(&l[below]) {
                z[r as usize] -= v * zj;
            }
        }
        for j in (0..n).rev() {
            let c = column(j);
            let below = c.start + 1..c.end;
            let mut zj = z[j];
            for (&r, &v) in self.row_idx[below.clone()].iter().zip(&l[below]) {
                zj -= v * z[r as usize];
            }
            z[j] = zj / l[c.start];
        }
    }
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
            .map_err(|_| SparseFailure::NotPositiveDefinite)?;
        if let Some(plan) = &self.plan {
            for (o, &k) in self.ordered.iter_mut().zip(&plan.order) {
                *o = self.l_values[k as usize];
            }
        }
        self.valid = true;
        Ok(())
    }

    /// The smallest over the largest diagonal entry of L, for a simplicial factor (None for
    /// a supernodal one). The Cholesky pivots L_jj² of AᵀA lie between its extreme eigenvalues,
    /// so σ_min(A)/σ_max(A) is at most this ratio: a small one is a nearly dependent set of
    /// columns (an idle spin, a singular configuration) whose normal equations answer with
    /// roundoff amplified beyond use, never a false alarm on a well-conditioned system.
    pub fn pivot_ratio(&self, s: &SparseStructure) -> Option<f64> {
        let faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(sym) = s.symbolic.raw()
        else {
            return None;
        };
        let (col_ptr, row_idx) = (sym.col_ptr(), sym.row_idx());
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for j in 0..s.unknowns {
            let (start, end) = (col_ptr[j] as usize, col_ptr[j + 1] as usize);
            // The diagonal is each column's first stored row; looked up, not assumed.
            let at = (start..end).find(|&k| row_idx[k] as usize == j)?;
            let d = self.l_values[at].abs();
            lo = lo.min(d);
            hi = hi.max(d);
        }
        Some(if hi > 0.0 { lo / hi } else { 0.0 })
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
                    plan.solve_in_place(&self.ordered, &mut self.work);
                    for (&w, &f) in self.work.iter().zip(forward) {
                        y[f as usize] = w;
                    }
                }
                None => plan.solve_in_place(&self.ordered, y),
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

    /// The same solve by faer alone (the reference for the direct sweeps, in tests).
    pub fn solve_normal_in_place_by_faer(&mut self, s: &SparseStructure, y: &mut [f64]) {
        let n = y.len();
        LltRef::new(&s.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(y, n, 1),
            s.par,
            MemStack::new(&mut self.solve_scratch),
        );
    }
}
