//! Sparse, structure-aware least squares on the loop-closure equations.
//!
//! The loop-closure Jacobian is block-sparse: a loop's six rows touch only its own joints, and
//! the short cycle basis of the graph crate keeps loops local. The solves here work on the
//! normal equations JᵀJ x = Jᵀb with a sparse Cholesky factorisation (faer), because J is tall
//! and rank-deficient by rows (overconstrained mechanisms) but of full column rank whenever the
//! inputs determine the motion, which is exactly when the solution is unique.
//!
//! Two things keep the cost linear in the size of the mechanism:
//! - A loop longer than [`DIRECT_TERMS`] (the one that goes round a ring of n units is ~4n
//!   joints long) would couple all its joints in JᵀJ, a dense block whose factorisation grows
//!   with n³. Such a loop is cut into segments of [`SEGMENT_TERMS`] terms chained by auxiliary
//!   unknowns, the running sum R_j of the loop's twists after segment j:
//!   Σ_{i∈seg j} c_i x_i + R_{j−1} − R_j = b_j, R_0 = R_m = 0. Summed over the segments this is
//!   the loop's equation, and R is determined by x, so the solution set is unchanged while
//!   every row touches a bounded number of unknowns.
//! - The pattern of JᵀJ is fixed by the topology: the symbolic analysis (fill-reducing
//!   ordering, elimination tree) is done once per structure and reused for every Newton
//!   iteration and every time step, and one numeric factorisation serves the Newton step, the
//!   velocity and the acceleration solve at a configuration.
//!
//! Normal equations square the condition number; one step of refinement on the original rows
//! (corrected semi-normal equations, Björck) restores the accuracy of a QR solve for the
//! well-conditioned systems met away from singularities, and the residual of every solve is
//! measured on the original rows, so an inaccurate or inconsistent solve is reported, not
//! returned. A non-positive pivot means the passive columns are dependent (a singular
//! configuration, inputs that do not determine the motion, or an idle freedom): that is an
//! `Err`, never a panic, and the caller falls back to the dense SVD, which names the cause.

use crate::model::{Factor, KinematicModel};
use faer::Side;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, factorize_symbolic_cholesky};
use faer::sparse::linalg::qr::{QrRef, SymbolicQr, factorize_symbolic_qr};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};
use screwkit_graph::FreedomId;
use std::ops::Range;
use std::sync::Arc;
use std::sync::OnceLock;

/// Loops with at most this many terms are one block of six rows.
pub const DIRECT_TERMS: usize = 24;
/// Longer loops are cut into segments of this many terms.
pub const SEGMENT_TERMS: usize = 8;

const NONE: u32 = u32::MAX;

/// A rate solve whose refined normal equations leave a relative residual above this is solved
/// again by sparse QR.
pub const QR_TRIGGER: f64 = 1e-12;

/// The most memory the QR fallback may take by default (its factors' values and indices); see
/// [`SparseStructure::with_qr_memory`].
pub const QR_MEMORY: usize = 256 << 20;

/// Refinement steps of the corrected semi-normal equations, at most.
const MAX_REFINEMENTS: usize = 6;

/// One column of a block: a loop term (its freedom's unknown) or one component of an auxiliary
/// running sum entering (+1) or leaving (−1) the block.
#[derive(Debug, Clone, Copy)]
enum Column {
    Term {
        term: u32,
        unknown: u32,
    },
    Aux {
        unknown: u32,
        component: u8,
        sign: f64,
    },
}

impl Column {
    fn unknown(self) -> u32 {
        match self {
            Column::Term { unknown, .. } | Column::Aux { unknown, .. } => unknown,
        }
    }
}

/// Six rows: a loop, or a segment of a long loop.
#[derive(Debug, Clone)]
struct Block {
    loop_index: usize,
    /// Flat term indices of the block.
    terms: Range<usize>,
    /// The block's columns in [`SparseStructure::columns`].
    columns: Range<usize>,
    /// The last block of its loop takes the loop-level right-hand side (residual, bias).
    last: bool,
}

/// Why a sparse solve did not give an answer.
#[derive(Debug, Clone, PartialEq)]
pub enum SparseFailure {
    /// A passive freedom appears in no loop: nothing determines it.
    Unconstrained {
        /// The freedom.
        freedom: FreedomId,
    },
    /// The normal matrix is not positive definite: the passive columns are dependent.
    NotPositiveDefinite,
    /// The solve left a relative residual above the consistency tolerance on the original rows.
    Inconsistent {
        /// The relative residual.
        residual: f64,
    },
    /// The refined normal equations left `residual` and the sparse QR that would resolve it is
    /// above the structure's memory limit for it (`qr_memory` bytes, [`QR_MEMORY`] unless set):
    /// too ill-conditioned for this solver.
    IllConditioned {
        /// The relative residual left.
        residual: f64,
        /// The QR's memory limit (bytes).
        qr_memory: usize,
    },
    /// faer reported something other than a numerical failure (out of memory, index overflow).
    Factorization(String),
}

impl std::fmt::Display for SparseFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SparseFailure::Unconstrained { freedom } => {
                write!(f, "freedom {freedom} is in no loop")
            }
            SparseFailure::NotPositiveDefinite => write!(
                f,
                "the passive columns are dependent (non-positive pivot): a singular configuration, or inputs that do not fix the motion here (the dense SVD that would tell which is beyond its size limit: analyse a smaller copy of the mechanism)"
            ),
            SparseFailure::IllConditioned {
                residual,
                qr_memory,
            } => write!(
                f,
                "the rate equations are too ill-conditioned for the sparse normal equations (relative residual {residual:.1e} after refinement) and their sparse QR would take more than {} MB",
                qr_memory >> 20
            ),
            SparseFailure::Inconsistent { residual } => {
                write!(
                    f,
                    "the equations have no exact solution (residual {residual:.1e})"
                )
            }
            SparseFailure::Factorization(e) => write!(f, "sparse factorisation failed: {e}"),
        }
    }
}

/// The fixed structure of the sparse system of a model with a set of unknown freedoms: blocks,
/// the pattern of the normal matrix and its symbolic Cholesky analysis.
#[derive(Debug, Clone)]
pub struct SparseStructure {
    /// Freedoms that are unknowns, in unknown order (auxiliary unknowns follow them).
    pub unknown_freedoms: Vec<usize>,
    /// Number of unknowns, auxiliary ones included.
    pub unknowns: usize,
    /// Unknown of each freedom, or `NONE` for the known ones (inputs).
    unknown_of: Vec<u32>,
    /// First flat term index of each loop; `term_offset[loops]` is the total.
    pub term_offset: Vec<usize>,
    /// The freedom of each flat term.
    term_freedoms: Vec<u32>,
    blocks: Vec<Block>,
    columns: Vec<Column>,
    /// (slot in the normal matrix's values, first column, second column) per pair of a block.
    pairs: Vec<(u32, u32, u32)>,
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    symbolic: Arc<SymbolicCholesky<u32>>,
    /// The threads of the numeric factorisations and solves (see [`SparseStructure::with_par`]).
    par: Par,
    /// The system matrix A itself (6 rows per block) for the QR fallback, laid out the first
    /// time a solve needs it (the rank decision and most solves never do).
    qr_layout: OnceLock<QrLayout>,
    /// Its symbolic QR analysis, made the first time a solve needs it.
    symbolic_qr: OnceLock<Result<Arc<SymbolicQr<u32>>, String>>,
    /// The most memory that QR may take, bytes.
    qr_memory: usize,
}

/// A's pattern, column-major, and where each entry's value comes from.
#[derive(Debug, Clone)]
struct QrLayout {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    source: Vec<Entry>,
}

impl QrLayout {
    /// Six rows per block; a term fills its six, a running sum one.
    fn new(blocks: &[Block], columns: &[Column], unknowns: usize) -> Self {
        let mut a_entries: Vec<(u32, u32, Entry)> = Vec::new();
        for (b, block) in blocks.iter().enumerate() {
            let row = 6 * b as u32;
            for col in &columns[block.columns.clone()] {
                match *col {
                    Column::Term { term, unknown } => {
                        for r in 0..6u8 {
                            a_entries.push((
                                unknown,
                                row + u32::from(r),
                                Entry::Term { term, component: r },
                            ));
                        }
                    }
                    Column::Aux {
                        unknown,
                        component,
                        sign,
                    } => {
                        a_entries.push((unknown, row + u32::from(component), Entry::Constant(sign)))
                    }
                }
            }
        }
        a_entries.sort_unstable_by_key(|&(c, r, _)| (c, r));
        let mut col_ptr = vec![0u32; unknowns + 1];
        for &(c, _, _) in &a_entries {
            col_ptr[c as usize + 1] += 1;
        }
        for c in 0..unknowns {
            col_ptr[c + 1] += col_ptr[c];
        }
        Self {
            col_ptr,
            row_idx: a_entries.iter().map(|&(_, r, _)| r).collect(),
            source: a_entries.iter().map(|&(_, _, e)| e).collect(),
        }
    }
}

/// The value of an entry of A: a component of a term's column, or ±1 of a running sum.
#[derive(Debug, Clone, Copy)]
enum Entry {
    Term { term: u32, component: u8 },
    Constant(f64),
}

impl SparseStructure {
    /// The structure for `model` with the freedoms in `unknown_freedoms` as unknowns.
    pub fn new(model: &KinematicModel, unknown_freedoms: &[usize]) -> Result<Self, SparseFailure> {
        Self::from_loops(&model.loops, model.freedom_count(), unknown_freedoms)
    }

    /// The structure for loops `loops` (each loop's factors, as [`KinematicModel::loops`]) over
    /// `freedoms` freedoms: what [`SparseStructure::new`] reads of the model.
    pub(crate) fn from_loops(
        loops: &[Vec<Factor>],
        freedoms: usize,
        unknown_freedoms: &[usize],
    ) -> Result<Self, SparseFailure> {
        let mut unknown_of = vec![NONE; freedoms];
        for (u, &f) in unknown_freedoms.iter().enumerate() {
            unknown_of[f] = u as u32;
        }
        let mut term_offset = Vec::with_capacity(loops.len() + 1);
        let mut total = 0usize;
        for factors in loops {
            term_offset.push(total);
            total += factors.len();
        }
        term_offset.push(total);
        let term_freedoms: Vec<u32> = loops.iter().flatten().map(|f| f.freedom as u32).collect();
        if total >= NONE as usize {
            return Err(SparseFailure::Factorization(
                "more loop terms than 32-bit indices hold".into(),
            ));
        }
        let mut unknowns = unknown_freedoms.len();
        let mut blocks = Vec::new();
        let mut columns = Vec::new();
        let mut pairs = Vec::new();
        let mut entries: Vec<(u32, u32)> = Vec::new();
        let mut used = vec![false; unknown_freedoms.len()];
        for (l, factors) in loops.iter().enumerate() {
            let len = factors.len();
            let segments: Vec<Range<usize>> = if len <= DIRECT_TERMS {
                std::iter::once(0..len).collect()
            } else {
                (0..len.div_ceil(SEGMENT_TERMS))
                    .map(|s| s * SEGMENT_TERMS..((s + 1) * SEGMENT_TERMS).min(len))
                    .collect()
            };
            let count = segments.len();
            let mut aux_in: Option<u32> = None;
            for (s, seg) in segments.into_iter().enumerate() {
                let col_start = columns.len();
                for i in seg.clone() {
                    let unknown = unknown_of[factors[i].freedom];
                    if unknown != NONE {
                        used[unknown as usize] = true;
                        columns.push(Column::Term {
                            term: (term_offset[l] + i) as u32,
                            unknown,
                        });
                    }
                }
                if let Some(a) = aux_in {
                    for c in 0..6u8 {
                        columns.push(Column::Aux {
                            unknown: a + u32::from(c),
                            component: c,
                            sign: 1.0,
                        });
                    }
                }
                let aux_out = (s + 1 < count).then(|| {
                    let a = unknowns as u32;
                    unknowns += 6;
                    a
                });
                if let Some(a) = aux_out {
                    for c in 0..6u8 {
                        columns.push(Column::Aux {
                            unknown: a + u32::from(c),
                            component: c,
                            sign: -1.0,
                        });
                    }
                }
                for p in col_start..columns.len() {
                    for q in p..columns.len() {
                        let (cp, cq) = (columns[p], columns[q]);
                        // Different components of running sums never meet in a row.
                        if let (Column::Aux { component: a, .. }, Column::Aux { component: b, .. }) =
                            (cp, cq)
                            && a != b
                        {
                            continue;
                        }
                        let (x, y) = (cp.unknown(), cq.unknown());
                        entries.push((x.min(y), x.max(y)));
                        pairs.push((0, p as u32, q as u32));
                    }
                }
                blocks.push(Block {
                    loop_index: l,
                    terms: term_offset[l] + seg.start..term_offset[l] + seg.end,
                    columns: col_start..columns.len(),
                    last: s + 1 == count,
                });
                aux_in = aux_out;
            }
        }
        if let Some(u) = used.iter().position(|&u| !u) {
            return Err(SparseFailure::Unconstrained {
                freedom: FreedomId::new(unknown_freedoms[u]),
            });
        }
        if unknowns >= NONE as usize {
            return Err(SparseFailure::Factorization(
                "more unknowns than 32-bit indices hold".into(),
            ));
        }
        let (col_ptr, row_idx) = pattern::lower_pattern(&entries, unknowns);
        for pair in &mut pairs {
            let (x, y) = (
                columns[pair.1 as usize].unknown(),
                columns[pair.2 as usize].unknown(),
            );
            let (c, r) = (x.min(y) as usize, x.max(y));
            let rows = &row_idx[col_ptr[c] as usize..col_ptr[c + 1] as usize];
            let at = rows
                .binary_search(&r)
                .expect("every pair's entry is in the pattern");
            pair.0 = col_ptr[c] + at as u32;
        }
        let pattern =
            SymbolicSparseColMatRef::new_checked(unknowns, unknowns, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map_err(|e| SparseFailure::Factorization(format!("{e:?}")))?;
        Ok(Self {
            qr_layout: OnceLock::new(),
            symbolic_qr: OnceLock::new(),
            qr_memory: QR_MEMORY,
            unknown_freedoms: unknown_freedoms.to_vec(),
            unknowns,
            unknown_of,
            term_offset,
            term_freedoms,
            blocks,
            columns,
            pairs,
            col_ptr,
            row_idx,
            symbolic: Arc::new(symbolic),
            par: Par::Seq,
        })
    }

    /// The same structure with its numeric factorisations and solves on `par`'s threads
    /// (default [`Par::Seq`]; [`crate::SolverOptions::par`] says why).
    pub fn with_par(mut self, par: Par) -> Self {
        self.par = par;
        self
    }

    /// The threads of its factorisations and solves.
    pub fn par(&self) -> Par {
        self.par
    }

    /// The pattern of A itself (six rows per block).
    fn a_pattern(&self) -> SymbolicSparseColMatRef<'_, u32> {
        let layout = self.qr_layout();
        SymbolicSparseColMatRef::new_checked(
            6 * self.blocks.len(),
            self.unknowns,
            &layout.col_ptr,
            None,
            &layout.row_idx,
        )
    }

    fn qr_layout(&self) -> &QrLayout {
        self.qr_layout
            .get_or_init(|| QrLayout::new(&self.blocks, &self.columns, self.unknowns))
    }

    /// Number of stored entries of the normal matrix's lower triangle.
    pub fn normal_entries(&self) -> usize {
        self.row_idx.len()
    }

    /// Number of six-row blocks.
    pub fn blocks(&self) -> usize {
        self.blocks.len()
    }

    /// The same structure with at most `bytes` for the sparse QR that rate solves fall back to
    /// when the normal equations are not accurate enough (default [`QR_MEMORY`]); above it such
    /// a solve fails as [`SparseFailure::IllConditioned`]. Set it before the first solve: the
    /// decision is made once per structure.
    pub fn with_qr_memory(mut self, bytes: usize) -> Self {
        self.qr_memory = bytes;
        self
    }

    /// The most memory the QR fallback may take, bytes.
    pub fn qr_memory(&self) -> usize {
        self.qr_memory
    }

    /// The unknown of a freedom, if it is one.
    pub fn unknown_of(&self, freedom: usize) -> Option<usize> {
        let u = self.unknown_of[freedom];
        (u != NONE).then_some(u as usize)
    }

    /// Factor the normal matrix for the term columns `c` (conditioned, one per flat term).
    pub fn factor(&self, c: &[[f64; 6]]) -> Result<SparseFactor<'_>, SparseFailure> {
        self.factor_shifted(c, 0.0)
    }

    /// Factor the normal matrix plus `shift` times the identity.
    pub fn factor_shifted(
        &self,
        c: &[[f64; 6]],
        shift: f64,
    ) -> Result<SparseFactor<'_>, SparseFailure> {
        let mut values = vec![0.0; self.row_idx.len()];
        // Rows are sorted and row ≥ column, so each column's first entry is its diagonal.
        for col in 0..self.unknowns {
            values[self.col_ptr[col] as usize] = shift;
        }
        self.add_pair_products(c, &mut values);
        let pattern = SymbolicSparseColMatRef::new_checked(
            self.unknowns,
            self.unknowns,
            &self.col_ptr,
            None,
            &self.row_idx,
        );
        let matrix = SparseColMatRef::new(pattern, &values);
        let mut l_values = Vec::new();
        l_values
            .try_reserve_exact(self.symbolic.len_val())
            .map_err(|e| SparseFailure::Factorization(format!("{e:?}")))?;
        l_values.resize(self.symbolic.len_val(), 0.0);
        let scratch = self
            .symbolic
            .factorize_numeric_llt_scratch::<f64>(self.par, Default::default());
        let mut buffer = MemBuffer::try_new(scratch)
            .map_err(|e| SparseFailure::Factorization(format!("{e:?}")))?;
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut l_values,
                matrix,
                Side::Lower,
                Default::default(),
                self.par,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            // Its one error is a non-positive pivot.
            .map_err(|_| SparseFailure::NotPositiveDefinite)?;
        Ok(SparseFactor {
            structure: self,
            l_values,
            c: c.to_vec(),
            qr: OnceLock::new(),
        })
    }
}

/// A factorised normal matrix at one configuration, with the term columns it was built from.
pub struct SparseFactor<'s> {
    structure: &'s SparseStructure,
    /// The numeric Cholesky factor of the normal matrix, on the structure's symbolic analysis.
    l_values: Vec<f64>,
    c: Vec<[f64; 6]>,
    /// A sparse QR of A (its indices and values on the structure's symbolic QR), made the
    /// first time the normal equations are not accurate enough.
    qr: OnceLock<Option<(Vec<u32>, Vec<f64>)>>,
}

impl SparseFactor<'_> {
    /// The structure this factorisation belongs to.
    pub fn structure(&self) -> &SparseStructure {
        self.structure
    }

    /// Whether a solve asked for the QR fallback and could not have it.
    pub fn qr_refused(&self) -> bool {
        matches!(self.qr.get(), Some(None))
    }

    /// A x per block (six rows each).
    fn apply(&self, x: &[f64]) -> Vec<[f64; 6]> {
        let s = self.structure;
        s.blocks
            .iter()
            .map(|b| {
                let mut out = [0.0; 6];
                for col in &s.columns[b.columns.clone()] {
                    match *col {
                        Column::Term { term, unknown } => {
                            let xu = x[unknown as usize];
                            for (o, ci) in out.iter_mut().zip(&self.c[term as usize]) {
                                *o += ci * xu;
                            }
                        }
                        Column::Aux {
                            unknown,
                            component,
                            sign,
                        } => out[component as usize] += sign * x[unknown as usize],
                    }
                }
                out
            })
            .collect()
    }

    /// Aᵀ r for block residuals `r`.
    fn apply_transpose(&self, r: &[[f64; 6]]) -> Vec<f64> {
        let s = self.structure;
        let mut out = vec![0.0; s.unknowns];
        for (b, rb) in s.blocks.iter().zip(r) {
            for col in &s.columns[b.columns.clone()] {
                match *col {
                    Column::Term { term, unknown } => {
                        out[unknown as usize] += dot(&self.c[term as usize], rb);
                    }
                    Column::Aux {
                        unknown,
                        component,
                        sign,
                    } => out[unknown as usize] += sign * rb[component as usize],
                }
            }
        }
        out
    }

    /// Solve the (shifted) normal equations for several right-hand sides at once, in place.
    pub fn normal_solve_in_place(&self, rhs: MatMut<'_, f64>) {
        let s = self.structure;
        let scratch = s.symbolic.solve_in_place_scratch::<f64>(rhs.ncols(), s.par);
        LltRef::new(&s.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            s.par,
            MemStack::new(&mut MemBuffer::new(scratch)),
        );
    }

    fn normal_solve(&self, rhs: Vec<f64>) -> Vec<f64> {
        let mut x = faer::Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]);
        self.normal_solve_in_place(x.as_mut());
        (0..rhs.len()).map(|i| x[(i, 0)]).collect()
    }

    /// Solve A x = b in the least-squares sense by corrected semi-normal equations. `b` is the
    /// right-hand side per block. Returns the unknowns and the relative residual
    /// |A x − b| / max(|b|, `floor`) on the original rows.
    pub fn solve(&self, b: &[[f64; 6]], floor: f64) -> (Vec<f64>, f64) {
        self.solve_with(b, floor, false)
    }

    /// As [`Self::solve`]; with `accurate`, a system the refined normal equations leave above
    /// [`QR_TRIGGER`] is solved again by sparse QR of A, which does not square the condition
    /// number (a long, ill-conditioned chain), and the better answer is kept.
    pub fn solve_with(&self, b: &[[f64; 6]], floor: f64, accurate: bool) -> (Vec<f64>, f64) {
        let mut x = self.normal_solve(self.apply_transpose(b));
        let residual = |x: &[f64]| -> Vec<[f64; 6]> {
            self.apply(x)
                .iter()
                .zip(b)
                .map(|(ax, bb)| std::array::from_fn(|i| bb[i] - ax[i]))
                .collect()
        };
        let norm = |v: &[[f64; 6]]| v.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
        let scale = norm(b).max(floor);
        let mut r = residual(&x);
        let mut rel = norm(&r) / scale;
        // Each refinement gains about as many digits as the normal equations lose (cond²·ε);
        // stop at roundoff or when a step no longer halves the residual.
        for _ in 0..MAX_REFINEMENTS {
            if rel <= 1e-15 {
                break;
            }
            let dx = self.normal_solve(self.apply_transpose(&r));
            let trial: Vec<f64> = x.iter().zip(&dx).map(|(a, d)| a + d).collect();
            let r_trial = residual(&trial);
            let rel_trial = norm(&r_trial) / scale;
            if rel_trial >= rel {
                break;
            }
            let halved = rel_trial < 0.5 * rel;
            x = trial;
            r = r_trial;
            rel = rel_trial;
            if !halved {
                break;
            }
        }
        if accurate
            && rel > QR_TRIGGER
            && let Some(qr) = self.qr()
        {
            let rows = 6 * self.structure.blocks.len();
            let mut rhs = faer::Mat::from_fn(rows, 1, |i, _| b[i / 6][i % 6]);
            qr_lstsq_in_place(qr, rhs.as_mut(), self.structure.par);
            let xq: Vec<f64> = (0..self.structure.unknowns).map(|i| rhs[(i, 0)]).collect();
            let rel_q = norm(&residual(&xq)) / scale;
            if rel_q < rel {
                return (xq, rel_q);
            }
        }
        (x, rel)
    }

    /// The sparse QR of A at this configuration, if faer can make it.
    pub(crate) fn qr(&self) -> Option<QrRef<'_, u32, f64>> {
        let s = self.structure;
        let (indices, values) = self
            .qr
            .get_or_init(|| {
                let symbolic = s
                    .symbolic_qr
                    .get_or_init(|| {
                        let pattern = s.a_pattern();
                        // The QR's factors can fill far beyond the normal equations' (a long
                        // planar chain); refuse it above the limit rather than swap.
                        let symbolic = factorize_symbolic_qr(pattern, Default::default())
                            .map_err(|e| format!("{e:?}"))?;
                        let bytes = 8 * symbolic.len_val() + 4 * symbolic.len_idx();
                        if bytes > s.qr_memory {
                            return Err(format!("the sparse QR would take {bytes} bytes"));
                        }
                        Ok(Arc::new(symbolic))
                    })
                    .as_ref()
                    .ok()?;
                let values: Vec<f64> = s
                    .qr_layout()
                    .source
                    .iter()
                    .map(|e| match *e {
                        Entry::Term { term, component } => {
                            self.c[term as usize][component as usize]
                        }
                        Entry::Constant(v) => v,
                    })
                    .collect();
                let pattern = s.a_pattern();
                let (mut q_indices, mut q_values) = (Vec::new(), Vec::new());
                q_indices.try_reserve_exact(symbolic.len_idx()).ok()?;
                q_values.try_reserve_exact(symbolic.len_val()).ok()?;
                q_indices.resize(symbolic.len_idx(), 0u32);
                q_values.resize(symbolic.len_val(), 0.0);
                let scratch =
                    symbolic.factorize_numeric_qr_scratch::<f64>(s.par, Default::default());
                symbolic.factorize_numeric_qr::<f64>(
                    &mut q_indices,
                    &mut q_values,
                    SparseColMatRef::new(pattern, &values),
                    s.par,
                    MemStack::new(&mut MemBuffer::try_new(scratch).ok()?),
                    Default::default(),
                );
                Some((q_indices, q_values))
            })
            .as_ref()?;
        let symbolic = s.symbolic_qr.get()?.as_ref().ok()?;
        // Safety: `indices` and `values` were written by `factorize_numeric_qr` on this very
        // symbolic analysis (as faer's own `Qr` holds them).
        Some(unsafe { QrRef::new_unchecked(symbolic, indices, values) })
    }

    /// Block right-hand sides from loop-level vectors (residual or bias, one per loop, placed
    /// on each loop's last block) minus the known freedoms' columns times their values.
    pub fn rhs(&self, per_loop: Option<&[[f64; 6]]>, known: &[f64]) -> Vec<[f64; 6]> {
        let s = self.structure;
        s.blocks
            .iter()
            .map(|b| {
                let mut out = match per_loop {
                    Some(v) if b.last => v[b.loop_index],
                    _ => [0.0; 6],
                };
                for t in b.terms.clone() {
                    let f = s.term_freedoms[t] as usize;
                    if s.unknown_of[f] == NONE && known[f] != 0.0 {
                        for (o, ci) in out.iter_mut().zip(&self.c[t]) {
                            *o -= ci * known[f];
                        }
                    }
                }
                out
            })
            .collect()
    }
}

/// Overwrite the first columns-many rows of `rhs` with the least-squares solution by `qr`.
fn qr_lstsq_in_place(qr: QrRef<'_, u32, f64>, rhs: MatMut<'_, f64>, par: Par) {
    let scratch = qr
        .symbolic()
        .solve_in_place_scratch::<f64>(rhs.ncols(), par);
    qr.solve_in_place_with_conj(
        Conj::No,
        rhs,
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
    );
}

fn dot(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

mod loop_products;
mod pattern;
mod reuse;
pub use reuse::NumericFactor;

#[cfg(test)]
mod tests;

impl SparseStructure {
    /// Adds to `values` (the normal matrix's lower triangle, in the pattern's slots) the
    /// products of every pair of columns that share a slot, from the loop-term columns `c`
    /// (a running sum's columns are its ±1 unit entries). The one assembly of JᵀJ, for the
    /// factorisation here and the time step's reusable one (`sparse/reuse.rs`).
    pub(crate) fn add_pair_products(&self, c: &[[f64; 6]], values: &mut [f64]) {
        let column = |k: u32| self.columns[k as usize];
        for &(slot, p, q) in &self.pairs {
            values[slot as usize] += match (column(p), column(q)) {
                (Column::Term { term: a, .. }, Column::Term { term: b, .. }) => {
                    dot(&c[a as usize], &c[b as usize])
                }
                (
                    Column::Term { term, .. },
                    Column::Aux {
                        component, sign, ..
                    },
                )
                | (
                    Column::Aux {
                        component, sign, ..
                    },
                    Column::Term { term, .. },
                ) => sign * c[term as usize][component as usize],
                (Column::Aux { sign: s, .. }, Column::Aux { sign: t, .. }) => s * t,
            };
        }
    }
}
