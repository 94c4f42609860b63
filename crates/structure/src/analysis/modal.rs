//! Natural frequencies and mode shapes: K φ = ω² M φ by shift-invert block Krylov iteration
//! (block Lanczos with full reorthogonalisation, Grimes, Lewis & Simon 1994) on the sparse
//! Cholesky factor of K − σM.
//!
//! A block of b = max(k, 2) vectors is expanded by Z = (K − σM)⁻¹ M Q, M-orthonormalised against
//! the whole basis, and after every block step Rayleigh–Ritz on the expanded basis,
//! T = Qᵀ M Z, gives the Ritz values θ = 1/(ω² − σ). The k lowest have converged when each ω²
//! changes by at most `tolerance` relative to itself in one step and every Ritz residual is
//! small (`block_krylov`); a basis of an eigenvalue of multiplicity up to b is found whole
//! (symmetric sections give pairs). Compared with subspace iteration on 2k vectors this needs
//! several times fewer solves. Modes are mass-normalised (φᵀ M φ = 1). With σ = 0 a mechanism
//! is refused (as in statics); a negative σ admits free structures, whose rigid motions appear
//! at 0 Hz.

use super::factor::{Factor, start_vectors};
use crate::assembly::{self, Assembled, DofMap, matvec};
use crate::error::StructureError;
use crate::model::{Model, NodeId};
use faer::Par;
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{DMatrix, DVector};

/// Options of [`modal`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// How many of the lowest modes.
    pub modes: usize,
    /// Relative change of each wanted eigenvalue in one block step that counts as converged.
    pub tolerance: f64,
    /// Largest number of block steps.
    pub max_iterations: usize,
    /// Shift σ (rad²/s²), zero or negative.
    pub shift: f64,
    /// faer's parallelism for a factorisation of its own (one thread by default: the same
    /// numbers on every machine).
    pub par: Par,
}

impl Default for ModalOptions {
    fn default() -> Self {
        ModalOptions {
            modes: 6,
            tolerance: 1e-10,
            max_iterations: 200,
            shift: 0.0,
            par: Par::Seq,
        }
    }
}

/// One natural mode of free vibration.
#[derive(Debug, Clone)]
pub struct Mode {
    /// ω² (rad²/s²).
    pub eigenvalue: f64,
    /// f = ω / 2π (Hz).
    pub frequency: f64,
    /// Per node: ux uy uz rx ry rz of the mass-normalised mode.
    pub shape: Vec<[f64; 6]>,
    /// The mode on the free reduced freedoms.
    pub reduced: Vec<f64>,
    /// ‖K φ − ω² M φ‖ / max(‖K φ‖, ω²‖M φ‖).
    pub residual: f64,
}

/// The lowest modes of a model and how the eigensolver reached them.
#[derive(Debug, Clone)]
pub struct ModalSolution {
    /// The modes found, by increasing eigenvalue.
    pub modes: Vec<Mode>,
    /// Block steps taken.
    pub iterations: usize,
    /// The largest Krylov basis (vectors).
    pub subspace: usize,
    /// The relative eigenvalue-change tolerance used ([`ModalOptions::tolerance`]).
    pub tolerance: f64,
    /// Total mass of the elements (kg).
    pub mass: f64,
}

/// The shift and the iteration limits make sense.
fn check(options: &ModalOptions) -> Result<(), StructureError> {
    if !(options.shift <= 0.0 && options.shift.is_finite()) {
        return Err(StructureError::Model(format!(
            "the modal shift must be zero or negative, got {}",
            options.shift
        )));
    }
    if options.tolerance.is_nan() || options.tolerance <= 0.0 || options.max_iterations == 0 {
        return Err(StructureError::Model(
            "the modal tolerance must be positive and the iteration limit at least one".into(),
        ));
    }
    Ok(())
}

/// The lowest [`ModalOptions::modes`] modes of K φ = ω² M φ on the free freedoms (consistent
/// mass) by shift-invert block Krylov; with the default zero shift a mechanism is refused.
pub fn modal(model: &Model, options: &ModalOptions) -> Result<ModalSolution, StructureError> {
    check(options)?;
    let map = DofMap::new(model)?;
    let asm = assembly::stiffness(model, &map)?;
    modal_on(model, &map, &asm, None, options)
}

/// [`modal`] on an assembled model; `factor`, when given, must be the factor of the stiffness
/// `asm.k_ff` itself (the static solution's), and is used when the shift is zero.
pub fn modal_on(
    model: &Model,
    map: &DofMap,
    asm: &Assembled,
    factor: Option<&Factor>,
    options: &ModalOptions,
) -> Result<ModalSolution, StructureError> {
    check(options)?;
    let k_wanted = options.modes;
    let n = map.free;
    if k_wanted == 0 || k_wanted > n {
        return Err(StructureError::Model(format!(
            "asked for {k_wanted} modes of a model with {n} free freedoms"
        )));
    }
    let m = assembly::mass(model, map, &asm.frames)?;
    let own;
    let factor = match factor {
        Some(f) if options.shift == 0.0 => f,
        _ => {
            own = Factor::new(&combine(&asm.k_ff, &m, -options.shift)?, map, options.par)?;
            &own
        }
    };
    let pencil = Pencil {
        factor,
        inner: &m,
        operand: None,
        block: k_wanted.max(2),
    };
    let (theta, x, iterations, subspace) =
        block_krylov(&pencil, k_wanted, options.tolerance, options.max_iterations)?;
    let modes = (0..k_wanted)
        .map(|i| {
            let phi = x[i].clone();
            let omega2 = (1.0 / theta[i] + options.shift).max(0.0);
            let kphi = matvec(&asm.k_ff, &phi);
            let mphi = matvec(&m, &phi);
            let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|a| a * a).sum::<f64>().sqrt();
            let scale = norm(&mut kphi.iter().copied())
                .max(omega2 * norm(&mut mphi.iter().copied()))
                .max(f64::MIN_POSITIVE);
            let residual = norm(&mut kphi.iter().zip(&mphi).map(|(a, b)| a - omega2 * b)) / scale;
            Mode {
                eigenvalue: omega2,
                frequency: omega2.sqrt() / (2.0 * std::f64::consts::PI),
                shape: (0..model.nodes.len())
                    .map(|j| map.node_displacement(NodeId(j), &phi))
                    .collect(),
                reduced: phi,
                residual,
            }
        })
        .collect();
    Ok(ModalSolution {
        modes,
        iterations,
        subspace,
        tolerance: options.tolerance,
        mass: model.mass()?,
    })
}

/// A + α B for two square CSC matrices.
fn combine(
    a: &SparseColMat<usize, f64>,
    b: &SparseColMat<usize, f64>,
    alpha: f64,
) -> Result<SparseColMat<usize, f64>, StructureError> {
    let mut t = Vec::new();
    for (mat, c) in [(a, 1.0), (b, alpha)] {
        if c == 0.0 {
            continue;
        }
        let (cp, ri, v) = (
            mat.symbolic().col_ptr(),
            mat.symbolic().row_idx(),
            mat.val(),
        );
        for j in 0..mat.ncols() {
            for p in cp[j]..cp[j + 1] {
                t.push(Triplet::new(ri[p], j, c * v[p]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(a.nrows(), a.ncols(), &t)
        .map_err(|e| StructureError::Numerical(format!("sparse assembly: {e:?}")))
}

/// The M-norm below which a vector orthogonalised against the basis counts as in its span
/// (relative to its norm before): the Krylov space has deflated.
const DEFLATION: f64 = 1e-10;

/// A growing M-orthonormal basis Q (with M Q) in preallocated columns.
struct Basis {
    q: DMatrix<f64>,
    mq: DMatrix<f64>,
    len: usize,
}

impl Basis {
    fn new(n: usize, capacity: usize) -> Self {
        Basis {
            q: DMatrix::zeros(n, capacity),
            mq: DMatrix::zeros(n, capacity),
            len: 0,
        }
    }

    /// M-orthonormalise the columns of `w` against the basis (block classical Gram–Schmidt,
    /// twice) and among themselves, appending those not in its span; returns how many.
    fn append(&mut self, m: &SparseColMat<usize, f64>, mut w: DMatrix<f64>) -> usize {
        let before: Vec<f64> = (0..w.ncols())
            .map(|j| {
                let c: Vec<f64> = w.column(j).iter().copied().collect();
                w.column(j)
                    .dot(&DVector::from_vec(matvec(m, &c)))
                    .max(0.0)
                    .sqrt()
            })
            .collect();
        let start = self.len;
        if start > 0 {
            for _ in 0..2 {
                let c = self.mq.columns(0, start).transpose() * &w;
                w -= self.q.columns(0, start) * c;
            }
        }
        for (j, &before) in before.iter().enumerate() {
            if before == 0.0 || !before.is_finite() || self.len == self.q.ncols() {
                continue;
            }
            let mut v: DVector<f64> = w.column(j).into_owned();
            for _ in 0..2 {
                for i in start..self.len {
                    let c = self.mq.column(i).dot(&v);
                    v.axpy(-c, &self.q.column(i), 1.0);
                }
            }
            let mv = DVector::from_vec(matvec(m, v.as_slice()));
            let after = v.dot(&mv).max(0.0).sqrt();
            if after <= DEFLATION * before {
                continue;
            }
            self.q.column_mut(self.len).copy_from(&(v / after));
            self.mq.column_mut(self.len).copy_from(&(mv / after));
            self.len += 1;
        }
        self.len - start
    }
}

/// The symmetric eigenproblem [`block_krylov`] solves: the largest eigenvalues θ of
/// A = F⁻¹ B, F the factored matrix, self-adjoint in the inner product of `inner` = W
/// (positive definite, with W A symmetric). Modes: F = K − σM, B = W = M, θ = 1/(ω² − σ), all
/// positive. Buckling: F = W = K, B = −K_G, θ = 1/λ, of either sign.
pub(crate) struct Pencil<'a> {
    pub factor: &'a Factor,
    pub inner: &'a SparseColMat<usize, f64>,
    /// B when it is not W: the matrix and the factor it is scaled by.
    pub operand: Option<(&'a SparseColMat<usize, f64>, f64)>,
    /// Vectors per block step, at least the modes wanted (and 2).
    pub block: usize,
}

/// With an `operand` (B ≠ W, indefinite) a Ritz value at most this times the largest |θ|
/// counts as zero: roundoff in B, not an eigenvalue; its change is measured against that
/// largest |θ| and its residual is not required.
const INDEFINITE_FLOOR: f64 = 1e-10;

/// The `k` largest eigenvalues θ of A = (K − σM)⁻¹M, θ = 1/(ω² − σ), by block Krylov
/// iteration: block Lanczos with full reorthogonalisation in the M inner product (Grimes, Lewis
/// & Simon 1994, *SIAM J. Matrix Anal. Appl.* 15, 228), a block of b = max(k, 2) vectors, so
/// an eigenvalue of multiplicity up to b is found whole, and Rayleigh–Ritz on the expanded
/// basis (T = Qᵀ M Z, Z = A Q) after every block step. Converged when each wanted μ = 1/θ
/// changed by at most `tolerance` relative to itself in the last step and each Ritz pair's
/// residual ‖A y − θ y‖_M / θ is at most 10⁻³ √tolerance (floor 10⁻¹³). The basis restarts
/// from the current Ritz vectors when it would pass max(12 b, 60) vectors. Written here with
/// the modal names (M is W, (K − σM)⁻¹ is F⁻¹); see [`Pencil`] for the buckling problem.
/// Returns θ descending, the modes (A y, W-normalised: one more inverse iteration, free), the
/// block steps and the largest basis.
#[allow(clippy::type_complexity)]
pub(crate) fn block_krylov(
    pencil: &Pencil,
    k: usize,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(Vec<f64>, Vec<Vec<f64>>, usize, usize), StructureError> {
    let (factor, m) = (pencil.factor, pencil.inner);
    let n = m.nrows();
    let b = pencil.block.max(k).max(2).min(n);
    let max_basis = (12 * b).max(60).min(n);
    let residual_tolerance = (1e-3 * tolerance.sqrt()).max(1e-13);
    let mut start = start_vectors(n, b, 11);
    let (mut steps, mut largest) = (0, 0);
    let mut previous: Option<Vec<f64>> = None;
    let mut change = f64::INFINITY;
    loop {
        let mut basis = Basis::new(n, max_basis + b);
        let mut z = DMatrix::<f64>::zeros(n, max_basis + b);
        let mut t = DMatrix::<f64>::zeros(max_basis + b, max_basis + b);
        let mut expanded = 0;
        basis.append(m, start);
        let restart = loop {
            let fresh = basis.len - expanded;
            if fresh == 0 {
                if expanded < k {
                    return Err(StructureError::Numerical(format!(
                        "the Krylov space of the modal analysis closed at {expanded} vectors, fewer than the {k} modes asked for"
                    )));
                }
            } else {
                steps += 1;
                let mut rhs = match pencil.operand {
                    None => basis.mq.columns(expanded, fresh).into_owned(),
                    Some((b, c)) => {
                        let mut r = DMatrix::zeros(n, fresh);
                        for j in 0..fresh {
                            let q: Vec<f64> =
                                basis.q.column(expanded + j).iter().copied().collect();
                            let bq = matvec(b, &q);
                            r.column_mut(j)
                                .iter_mut()
                                .zip(bq)
                                .for_each(|(x, y)| *x = c * y);
                        }
                        r
                    }
                };
                factor.solve_in_place(&mut rhs);
                z.columns_mut(expanded, fresh).copy_from(&rhs);
                let e = expanded + fresh;
                // T = Qᵀ M Z on the new columns, mirrored.
                let tc = basis.mq.columns(0, e).transpose() * &rhs;
                t.view_mut((0, expanded), (e, fresh)).copy_from(&tc);
                t.view_mut((expanded, 0), (fresh, e))
                    .copy_from(&tc.transpose());
                expanded = e;
                basis.append(m, rhs);
                largest = largest.max(basis.len);
            }
            let e = expanded;
            let exhausted = basis.len == expanded;
            if e < k {
                continue;
            }
            let te = t.view((0, 0), (e, e));
            let eig = ((te + te.transpose()) * 0.5).symmetric_eigen();
            let mut order: Vec<usize> = (0..e).collect();
            order.sort_by(|&a, &c| eig.eigenvalues[c].total_cmp(&eig.eigenvalues[a]));
            let keep = b.min(e);
            let theta: Vec<f64> = order[..keep].iter().map(|&i| eig.eigenvalues[i]).collect();
            if theta[..k].iter().any(|t| t.is_nan())
                || pencil.operand.is_none() && theta[..k].iter().any(|&t| t <= 0.0)
            {
                return Err(StructureError::Numerical(
                    "the shifted stiffness is not positive definite on the Krylov space of the modal analysis".into(),
                ));
            }
            // The Ritz values that count as nonzero (all of them for the modes).
            let scale = eig.eigenvalues.iter().fold(0.0f64, |a, t| a.max(t.abs()));
            let floor = match pencil.operand {
                None => 0.0,
                Some(_) => INDEFINITE_FLOOR * scale,
            };
            let wanted = |t: f64| t > floor;
            if let Some(prev) = &previous {
                change = (0..k)
                    .map(|i| {
                        let (t, p): (f64, f64) = (theta[i], prev[i]);
                        if wanted(t) && wanted(p) {
                            // The eigenvalue μ = 1/θ relative to itself.
                            (1.0 / t - 1.0 / p).abs() / (1.0 / t).abs().max(f64::MIN_POSITIVE)
                        } else {
                            (t - p).abs() / scale.max(f64::MIN_POSITIVE)
                        }
                    })
                    .fold(0.0, f64::max);
            }
            previous = Some(theta[..k].to_vec());
            let full = basis.len + b > max_basis;
            if !(exhausted || full || change <= tolerance) {
                if steps >= max_iterations {
                    break None;
                }
                continue;
            }
            // Ritz pairs: Y = Q S, A Y = Z S.
            let s = DMatrix::from_fn(e, keep, |i, j| eig.eigenvectors[(i, order[j])]);
            let y = basis.q.columns(0, e) * &s;
            let ay = z.columns(0, e) * &s;
            let mut worst = 0.0f64;
            for (r, th) in theta.iter().enumerate().take(k) {
                if !wanted(*th) {
                    continue;
                }
                let res: Vec<f64> = ay
                    .column(r)
                    .iter()
                    .zip(y.column(r).iter())
                    .map(|(a, x)| a - th * x)
                    .collect();
                let norm = DVector::from_vec(matvec(m, &res))
                    .dot(&DVector::from_vec(res))
                    .max(0.0)
                    .sqrt();
                worst = worst.max(norm / th);
            }
            if exhausted || (change <= tolerance && worst <= residual_tolerance) {
                let modes = (0..k)
                    .map(|r| {
                        let v: Vec<f64> = ay.column(r).iter().copied().collect();
                        let norm = DVector::from_vec(matvec(m, &v))
                            .dot(&DVector::from_column_slice(&v))
                            .max(f64::MIN_POSITIVE)
                            .sqrt();
                        v.into_iter().map(|x| x / norm).collect()
                    })
                    .collect();
                return Ok((theta[..k].to_vec(), modes, steps, largest));
            }
            change = change.max(worst);
            if steps >= max_iterations {
                break None;
            }
            if full {
                break Some(ay);
            }
        };
        match restart {
            Some(ay) => start = ay,
            None => {
                return Err(StructureError::NotConverged {
                    iterations: steps,
                    change,
                    tolerance,
                });
            }
        }
    }
}
