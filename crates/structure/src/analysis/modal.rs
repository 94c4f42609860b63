//! Natural frequencies and mode shapes: K φ = ω² M φ by shift-invert subspace iteration
//! (Bathe, *Finite Element Procedures*, §11.6) on the sparse Cholesky factor of K − σM.
//!
//! p = max(2k, k + 8) vectors (at most the number of freedoms) are iterated: Z = (K − σM)⁻¹ M X,
//! then Rayleigh–Ritz with K̂ = Zᵀ(K − σM)Z = Zᵀ M X and M̂ = Zᵀ M Z, solved densely. The k lowest
//! Ritz values have converged when each changes by at most `tolerance` relative to itself in one
//! iteration. Modes are mass-normalised (φᵀ M φ = 1). With σ = 0 a mechanism is refused (as in
//! statics); a negative σ admits free structures, whose rigid motions appear at 0 Hz.

use super::factor::{Factor, start_vectors};
use crate::assembly::{self, DofMap, matvec};
use crate::error::StructureError;
use crate::model::{Model, NodeId};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{DMatrix, DVector};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// How many of the lowest modes.
    pub modes: usize,
    /// Relative change of each wanted eigenvalue between iterations that counts as converged.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Shift σ (rad²/s²), zero or negative.
    pub shift: f64,
}

impl Default for ModalOptions {
    fn default() -> Self {
        ModalOptions {
            modes: 6,
            tolerance: 1e-10,
            max_iterations: 200,
            shift: 0.0,
        }
    }
}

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

#[derive(Debug, Clone)]
pub struct ModalSolution {
    pub modes: Vec<Mode>,
    pub iterations: usize,
    /// Number of iteration vectors p.
    pub subspace: usize,
    pub tolerance: f64,
    /// Total mass of the elements (kg).
    pub mass: f64,
}

pub fn modal(model: &Model, options: &ModalOptions) -> Result<ModalSolution, StructureError> {
    let k_wanted = options.modes;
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
    let map = DofMap::new(model)?;
    let n = map.free;
    if k_wanted == 0 || k_wanted > n {
        return Err(StructureError::Model(format!(
            "asked for {k_wanted} modes of a model with {n} free freedoms"
        )));
    }
    let asm = assembly::stiffness(model, &map)?;
    let m = assembly::mass(model, &map, &asm.frames)?;
    let shifted = combine(&asm.k_ff, &m, -options.shift)?;
    let factor = Factor::new(&shifted, &map)?;
    let p = (2 * k_wanted).max(k_wanted + 8).min(n);
    let mut x = start_vectors(n, p, 11);
    let mut previous: Option<Vec<f64>> = None;
    let mut change = f64::INFINITY;
    let (mut mu, mut iterations) = (Vec::new(), 0);
    while iterations < options.max_iterations {
        iterations += 1;
        let y = apply(&m, &x);
        let mut z = y.clone();
        factor.solve_in_place(&mut z);
        let kh = symmetric(z.transpose() * &y);
        let mh = symmetric(z.transpose() * apply(&m, &z));
        let (values, q) = generalized_eigen(&kh, &mh)?;
        x = &z * q;
        mu = values;
        if let Some(prev) = &previous {
            change = (0..k_wanted)
                .map(|i| (mu[i] - prev[i]).abs() / mu[i].abs().max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max);
            if change <= options.tolerance {
                break;
            }
        }
        previous = Some(mu.clone());
    }
    if change > options.tolerance {
        return Err(StructureError::NotConverged {
            iterations,
            change,
            tolerance: options.tolerance,
        });
    }
    let modes = (0..k_wanted)
        .map(|i| {
            let phi: Vec<f64> = x.column(i).iter().copied().collect();
            let omega2 = (mu[i] + options.shift).max(0.0);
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
        subspace: p,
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

fn apply(a: &SparseColMat<usize, f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let mut y = DMatrix::zeros(x.nrows(), x.ncols());
    for j in 0..x.ncols() {
        let col: Vec<f64> = x.column(j).iter().copied().collect();
        y.set_column(j, &DVector::from_vec(matvec(a, &col)));
    }
    y
}

fn symmetric(a: DMatrix<f64>) -> DMatrix<f64> {
    (&a + a.transpose()) * 0.5
}

/// K̂ q = μ M̂ q for small dense symmetric K̂ and positive definite M̂: eigenvalues ascending,
/// eigenvectors M̂-orthonormal in the columns.
fn generalized_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), StructureError> {
    let chol = m.clone().cholesky().ok_or_else(|| {
        StructureError::Mass("the projected mass lost positive definiteness".into())
    })?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| StructureError::Mass("the projected mass is singular".into()))?;
    let c = symmetric(&linv * k * linv.transpose());
    let size = c.nrows();
    let eig = c.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let v = DMatrix::from_fn(size, size, |i, j| eig.eigenvectors[(i, order[j])]);
    Ok((values, linv.transpose() * v))
}
