//! Linear static analysis: displacements, reactions, element end forces and von Mises stress at
//! the outer fibres, one factorisation for every load case.

use super::factor::Factor;
use crate::assembly::{self, Assembled, DofMap, matvec};
use crate::element::{Frame, Vector12};
use crate::error::StructureError;
use crate::model::{Model, NodeId};
use faer::Par;
use nalgebra::DMatrix;

/// Peak stresses of an element (Pa), evaluated at its two ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementStress {
    /// Largest von Mises stress at the outer fibre: σ = |N|/A + bending, τ = |T|c/J.
    pub von_mises: f64,
    /// Which end (0 or 1) it is at.
    pub end: usize,
    /// Largest von Mises stress at the neutral axis, where the transverse shear peaks
    /// (σ = |N|/A, τ = |T|c/J + τ_V with Jourawski's τ_V of a circle); zero for a generic section.
    pub von_mises_with_shear: f64,
}

/// The linear static response of a model to one load case.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// The load case's name.
    pub case: String,
    /// Per node: ux uy uz rx ry rz (m, rad), world axes.
    pub displacements: Vec<[f64; 6]>,
    /// Free reduced displacements (node freedoms and link releases), in [`DofMap`] order.
    pub reduced: Vec<f64>,
    /// Support reactions per supported node (forces and moments the supports apply, world).
    pub reactions: Vec<(NodeId, [f64; 6])>,
    /// Per element: forces on the element at its ends in local axes
    /// (Fx Fy Fz Mx My Mz at node 1, then at node 2).
    pub end_forces: Vec<Vector12>,
    /// Per element, when its section has an outer-fibre distance.
    pub stresses: Vec<Option<ElementStress>>,
    /// ‖f − K u‖ / ‖f‖ after one step of iterative refinement.
    pub residual: f64,
    /// The probe's smallest eigenvalue of the scaled stiffness over its Gershgorin bound
    /// (≈ 1/condition number): digits lost in the solve are about −log10 of it.
    pub smallest_relative_eigenvalue: f64,
}

/// Solve every load case of the model, on one thread ([`solve_static_on`] takes a [`Factor`]
/// made with any parallelism).
pub fn solve_static(model: &Model) -> Result<Vec<StaticSolution>, StructureError> {
    if model.cases.is_empty() {
        return Err(StructureError::Model("the model has no load case".into()));
    }
    let map = DofMap::new(model)?;
    let asm = assembly::stiffness(model, &map)?;
    let factor = Factor::new(&asm.k_ff, &map, Par::Seq)?;
    solve_static_on(model, &map, &asm, &factor)
}

/// [`solve_static`] on an assembled model and the factor of its stiffness `asm.k_ff`.
pub fn solve_static_on(
    model: &Model,
    map: &DofMap,
    asm: &Assembled,
    factor: &Factor,
) -> Result<Vec<StaticSolution>, StructureError> {
    if model.cases.is_empty() {
        return Err(StructureError::Model("the model has no load case".into()));
    }
    let n = map.free;
    let mut out = Vec::with_capacity(model.cases.len());
    for case in &model.cases {
        let (f_all, element_loads) = assembly::loads(model, map, &asm.frames, case);
        let f = &f_all[..n];
        let mut u = DMatrix::from_column_slice(n, 1, f);
        factor.solve_in_place(&mut u);
        let mut u: Vec<f64> = u.iter().copied().collect();
        // One step of iterative refinement, then the residual it leaves.
        let r: Vec<f64> = f
            .iter()
            .zip(matvec(&asm.k_ff, &u))
            .map(|(a, b)| a - b)
            .collect();
        let mut du = DMatrix::from_column_slice(n, 1, &r);
        factor.solve_in_place(&mut du);
        u.iter_mut().zip(du.iter()).for_each(|(a, b)| *a += b);
        let ku = matvec(&asm.k_ff, &u);
        let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
        let fnorm = norm(&mut f.iter().copied());
        let residual = if fnorm > 0.0 {
            norm(&mut f.iter().zip(&ku).map(|(a, b)| a - b)) / fnorm
        } else {
            0.0
        };
        let displacements: Vec<[f64; 6]> = (0..model.nodes.len())
            .map(|i| map.node_displacement(NodeId(i), &u))
            .collect();
        let reactions = reactions(map, &asm.k_sf, &u, &f_all[n..]);
        let end_forces: Vec<Vector12> = model
            .elements
            .iter()
            .zip(&asm.frames)
            .zip(&element_loads)
            .map(|((e, frame), load)| {
                let ue = Vector12::from_fn(|i, _| displacements[e.nodes[i / 6].0][i % 6]);
                // Λ (Kg ue − f) = Kl (Λ ue) − Λ f, without forming the world stiffness.
                frame.local_stiffness() * frame.to_local(&ue) - frame.to_local(load)
            })
            .collect();
        let stresses = asm
            .frames
            .iter()
            .zip(&end_forces)
            .map(|(f, ef)| stress(f, ef))
            .collect();
        out.push(StaticSolution {
            case: case.name.clone(),
            displacements,
            reduced: u,
            reactions,
            end_forces,
            stresses,
            residual,
            smallest_relative_eigenvalue: factor.smallest_relative_eigenvalue,
        });
    }
    Ok(out)
}

/// r = K_sf u − f_s at the fixed freedoms, gathered per node.
fn reactions(
    map: &DofMap,
    k_sf: &faer::sparse::SparseColMat<usize, f64>,
    u: &[f64],
    f_fixed: &[f64],
) -> Vec<(NodeId, [f64; 6])> {
    let ku = matvec(k_sf, u);
    let mut out: Vec<(NodeId, [f64; 6])> = Vec::new();
    for (i, name) in map.names[map.free..].iter().enumerate() {
        if let crate::error::Freedom::Node { node, dof } = *name {
            let r = ku[i] - f_fixed[i];
            match out.iter_mut().find(|(n, _)| *n == node) {
                Some((_, v)) => v[dof] = r,
                None => {
                    let mut v = [0.0; 6];
                    v[dof] = r;
                    out.push((node, v));
                }
            }
        }
    }
    out
}

/// Peak stresses at the two ends from the local end forces.
pub fn stress(frame: &Frame, f: &Vector12) -> Option<ElementStress> {
    let s = &frame.section;
    let c = s.outer_fibre()?;
    let (a, iy, iz, j) = (s.area(), s.iy(), s.iz(), s.torsion_constant());
    let mut best = ElementStress {
        von_mises: 0.0,
        end: 0,
        von_mises_with_shear: 0.0,
    };
    for end in 0..2 {
        let o = 6 * end;
        let (n, vy, vz, t, my, mz) = (f[o], f[o + 1], f[o + 2], f[o + 3], f[o + 4], f[o + 5]);
        let axial = n.abs() / a;
        let bending = if s.is_circular() {
            my.hypot(mz) * c / iy
        } else {
            my.abs() * c / iy + mz.abs() * c / iz
        };
        let tau_t = t.abs() * c / j;
        let vm = ((axial + bending).powi(2) + 3.0 * tau_t * tau_t).sqrt();
        // Jourawski at the neutral axis of a circle: τ = V Q / (I b), Q = ⅔(ro³ − ri³),
        // b = 2(ro − ri); for a solid circle 4V/3A.
        let tau_v = match *s {
            crate::section::Section::Tube { outer, wall } => {
                let (ro, ri) = (outer / 2.0, outer / 2.0 - wall);
                vy.hypot(vz) * (2.0 / 3.0) * (ro.powi(3) - ri.powi(3)) / (iy * 2.0 * wall)
            }
            crate::section::Section::Solid { .. } => 4.0 * vy.hypot(vz) / (3.0 * a),
            crate::section::Section::Generic { .. } => 0.0,
        };
        let vm_shear = (axial * axial + 3.0 * (tau_t + tau_v).powi(2)).sqrt();
        if vm > best.von_mises {
            best.von_mises = vm;
            best.end = end;
        }
        best.von_mises_with_shear = best.von_mises_with_shear.max(vm_shear);
    }
    Some(best)
}
