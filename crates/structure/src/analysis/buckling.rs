//! Linear (bifurcation) buckling: the load factors λ at which a load case, scaled by λ, makes the
//! structure lose stiffness — (K + λ K_G) φ = 0, K_G the geometric stiffness of the case's
//! element axial forces ([`crate::element::Frame::local_geometric_stiffness`]).
//!
//! K is positive definite on a supported structure and factored once (the static solution's
//! factor). With θ = 1/λ the problem is K⁻¹(−K_G) φ = θ φ, self-adjoint in the K inner product,
//! whose largest positive θ are the lowest positive λ: the same block Krylov iteration as the
//! modes ([`super::modal`](mod@super::modal)) with K in place of M. K_G is indefinite: a member in tension
//! stiffens (θ < 0: the load reversed would buckle it), so a case whose members are all in
//! tension has no positive λ — an answer, not an error. Linear buckling assumes the
//! pre-buckling deformation small and the axial forces proportional to the load.

use super::factor::Factor;
use super::modal::{Pencil, block_krylov};
use super::statics::{StaticSolution, solve_static_on};
use crate::assembly::{self, Assembled, DofMap, matvec};
use crate::error::StructureError;
use crate::model::{Model, NodeId};
use faer::Par;

/// What to compute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BucklingOptions {
    /// How many of the lowest positive load factors.
    pub modes: usize,
    /// Relative change of each wanted load factor in one block step that counts as converged.
    pub tolerance: f64,
    /// Largest number of block steps.
    pub max_iterations: usize,
    /// faer's parallelism for the factorisation [`buckling`] makes (one thread by default).
    pub par: Par,
}

impl Default for BucklingOptions {
    fn default() -> Self {
        BucklingOptions {
            modes: 1,
            // Looser than the modes' 1e-10: a frame of many identical members in like
            // compression has its lowest λ in a tight cluster (one per member or wave number),
            // through which the block iteration moves slowly; λ to 1e-6 is far inside what
            // linear buckling itself can promise.
            tolerance: 1e-6,
            max_iterations: 200,
            par: Par::Seq,
        }
    }
}

/// One buckling mode.
#[derive(Debug, Clone)]
pub struct BucklingMode {
    /// λ: the case's loads times λ are the critical loads.
    pub load_factor: f64,
    /// Per node: ux uy uz rx ry rz, scaled so that the largest node translation is 1 (the
    /// largest rotation when no node translates); the sign is arbitrary.
    pub shape: Vec<[f64; 6]>,
    /// The mode on the free reduced freedoms, K-normalised (φᵀ K φ = 1).
    pub reduced: Vec<f64>,
    /// ‖(K + λ K_G) φ‖ / max(‖K φ‖, λ ‖K_G φ‖).
    pub residual: f64,
}

/// The buckling analysis of one load case.
#[derive(Debug, Clone)]
pub struct BucklingSolution {
    /// The load case.
    pub case: String,
    /// The lowest positive load factors, ascending: at most as many as asked for, none when
    /// no member is in compression enough to buckle (see [`BucklingSolution::compressed`]).
    pub modes: Vec<BucklingMode>,
    /// Per element: the axial force of the case (N, tension positive, the mean of its ends).
    pub axial: Vec<f64>,
    /// How many elements are in compression.
    pub compressed: usize,
    /// Block steps taken.
    pub iterations: usize,
}

/// The lowest positive load factors of the model's load case named `case`.
pub fn buckling(
    model: &Model,
    case: &str,
    options: &BucklingOptions,
) -> Result<BucklingSolution, StructureError> {
    let map = DofMap::new(model)?;
    let asm = assembly::stiffness(model, &map)?;
    let factor = Factor::new(&asm.k_ff, &map, options.par)?;
    let statics = solve_static_on(model, &map, &asm, &factor)?;
    let solution = statics
        .iter()
        .find(|s| s.case == case)
        .ok_or_else(|| unknown_case(model, case))?;
    buckling_on(model, &map, &asm, &factor, solution, options)
}

/// "no load case `X`: the model's cases are …".
pub fn unknown_case(model: &Model, case: &str) -> StructureError {
    let names: Vec<String> = model
        .cases
        .iter()
        .map(|c| format!("`{}`", c.name))
        .collect();
    StructureError::Model(format!(
        "no load case `{case}` to buckle: the cases are {}",
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    ))
}

/// [`buckling`] on an assembled model, the factor of its stiffness `asm.k_ff` and the static
/// solution of the case.
pub fn buckling_on(
    model: &Model,
    map: &DofMap,
    asm: &Assembled,
    factor: &Factor,
    statics: &StaticSolution,
    options: &BucklingOptions,
) -> Result<BucklingSolution, StructureError> {
    let n = map.free;
    if options.modes == 0 || options.modes > n {
        return Err(StructureError::Model(format!(
            "asked for {} buckling modes of a model with {n} free freedoms",
            options.modes
        )));
    }
    if options.tolerance.is_nan() || options.tolerance <= 0.0 || options.max_iterations == 0 {
        return Err(StructureError::Model(
            "the buckling tolerance must be positive and the iteration limit at least one".into(),
        ));
    }
    // The end forces are on the element: at node 2 the axial force is +N in tension, at node 1
    // −N; with distributed load (self-weight) it varies along the element, hence the mean.
    let axial: Vec<f64> = statics
        .end_forces
        .iter()
        .map(|f| 0.5 * (f[6] - f[0]))
        .collect();
    let largest = axial.iter().fold(0.0f64, |a, p| a.max(p.abs()));
    // Forces of roundoff size in members that carry none are not compression.
    let compressed = axial.iter().filter(|&&p| p < -1e-12 * largest).count();
    let mut solution = BucklingSolution {
        case: statics.case.clone(),
        modes: Vec::new(),
        axial,
        compressed,
        iterations: 0,
    };
    if compressed == 0 {
        return Ok(solution);
    }
    let g = assembly::geometric_stiffness(model, map, &asm.frames, &solution.axial)?;
    let pencil = Pencil {
        factor,
        inner: &asm.k_ff,
        operand: Some((&g, -1.0)),
        // A ring of identical units buckles in clusters of nearly equal λ (one per wave
        // number); a block wider than the cluster keeps the iteration from crawling.
        block: (2 * options.modes).max(8),
    };
    let not_converged = |e| match e {
        StructureError::NotConverged {
            iterations,
            change,
            tolerance,
        } => StructureError::Numerical(format!(
            "the buckling iteration did not converge in {iterations} block steps: largest relative change of a load factor {change:.2e} above the tolerance {tolerance:.1e}"
        )),
        e => e,
    };
    let (theta, x, iterations, _) = block_krylov(
        &pencil,
        options.modes,
        options.tolerance,
        options.max_iterations,
    )
    .map_err(not_converged)?;
    solution.iterations = iterations;
    let scale = theta.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    for (t, phi) in theta.iter().zip(x) {
        if *t <= 1e-10 * scale {
            break;
        }
        solution.modes.push(mode(model, map, asm, &g, 1.0 / t, phi));
    }
    Ok(solution)
}

fn mode(
    model: &Model,
    map: &DofMap,
    asm: &Assembled,
    g: &assembly::Csc,
    lambda: f64,
    phi: Vec<f64>,
) -> BucklingMode {
    let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    let kphi = matvec(&asm.k_ff, &phi);
    let gphi = matvec(g, &phi);
    let r: Vec<f64> = kphi
        .iter()
        .zip(&gphi)
        .map(|(a, b)| a + lambda * b)
        .collect();
    let residual = norm(&r) / norm(&kphi).max(lambda * norm(&gphi)).max(f64::MIN_POSITIVE);
    let mut shape: Vec<[f64; 6]> = (0..model.nodes.len())
        .map(|j| map.node_displacement(NodeId(j), &phi))
        .collect();
    let largest = |range: std::ops::Range<usize>| {
        shape
            .iter()
            .map(|d| d[range.clone()].iter().map(|x| x * x).sum::<f64>().sqrt())
            .fold(0.0f64, f64::max)
    };
    let translation = largest(0..3);
    let s = if translation > 0.0 {
        translation
    } else {
        largest(3..6)
    };
    if s > 0.0 {
        shape.iter_mut().flatten().for_each(|x| *x /= s);
    }
    BucklingMode {
        load_factor: lambda,
        shape,
        reduced: phi,
        residual,
    }
}
