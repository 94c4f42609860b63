//! The 3D frame element: two nodes, six freedoms each, in local axes x (node 1 → node 2), y, z.
//!
//! Stiffness: Przemieniecki's (1968, *Theory of Matrix Structural Analysis*, §5.6) prismatic
//! beam with shear deformation, shear parameter Φ = 12EI/(κGAL²) per bending plane; Φ = 0 is the
//! Euler–Bernoulli element. These are the exact static stiffness of the Timoshenko beam, so
//! static nodal results under nodal loads are exact for any mesh.
//!
//! Mass: the consistent mass of the same (interdependent, exact static) shape functions, with
//! translational and rotary inertia — Przemieniecki §11.4, in the form of Friedman & Kosmatka
//! (1993, *Computers & Structures* 47, 473); at Φ = 0 it is the classical Archer consistent mass
//! (ρAL/420 [156 22L 54 −13L …] plus ρI/30L [36 3L −36 3L …]). Torsion ρI_pL/6 [2 1; 1 2].
//!
//! Local freedom order: u1 v1 w1 θx1 θy1 θz1 u2 v2 w2 θx2 θy2 θz2. Bending in x–y uses Iz and
//! θz = dv/dx; bending in x–z uses Iy and θy = −dw/dx (right-handed axes), hence the sign flips.

use crate::error::StructureError;
use crate::material::Material;
use crate::model::ElementId;
use crate::section::Section;
use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3};

/// A 12×12 element matrix over the end freedoms (node 1's ux uy uz rx ry rz, then node 2's).
pub type Matrix12 = SMatrix<f64, 12, 12>;
/// A 12-vector over an element's end freedoms, ordered as [`Matrix12`].
pub type Vector12 = SVector<f64, 12>;
/// End forces of an element's six independent internal forces (see [`Frame::basic_forces`]).
pub type Matrix12x6 = SMatrix<f64, 12, 6>;

/// Beam theory of an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BeamTheory {
    /// Shear-deformable, Cowper's shear coefficient (the default, as the contract says).
    #[default]
    Timoshenko,
    /// No shear deformation (Φ = 0).
    EulerBernoulli,
}

/// The geometry and stiffness data of one element, ready to produce its matrices.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Length between the end nodes (m).
    pub length: f64,
    /// Rows are the local axes x, y, z in world coordinates (local = R · world).
    pub rotation: Matrix3<f64>,
    /// Cross-section, in local y–z.
    pub section: Section,
    /// Material.
    pub material: Material,
    /// Shear parameter Φy = 12 E Iz / (κ G A L²) for bending in x–y; 0 for Euler–Bernoulli
    /// or a section rigid in shear.
    pub phi_y: f64,
    /// Shear parameter Φz = 12 E Iy / (κ G A L²) for bending in x–z; 0 likewise.
    pub phi_z: f64,
}

/// The local axes of a member from node positions and a reference vector lying in the local
/// x–y plane. Without one: world Z, or world X for a member within 0.1° of world Z.
pub fn local_axes(
    x1: &Vector3<f64>,
    x2: &Vector3<f64>,
    reference: Option<Vector3<f64>>,
) -> Result<(f64, Matrix3<f64>), String> {
    let d = x2 - x1;
    let length = d.norm();
    if !(length.is_finite() && length > 0.0) {
        return Err(format!("its two nodes coincide (length {length} m)"));
    }
    let ex = d / length;
    let v = match reference {
        Some(v) => v,
        None if ex.z.abs() < (0.1f64).to_radians().cos() => Vector3::z(),
        None => Vector3::x(),
    };
    let ez = ex.cross(&v);
    let n = ez.norm();
    if n.is_nan() || n <= 1e-6 * v.norm() {
        return Err(format!(
            "its reference vector {v:?} is parallel to the member axis {ex:?}: give one across it"
        ));
    }
    let ez = ez / n;
    let ey = ez.cross(&ex);
    Ok((
        length,
        Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]),
    ))
}

impl Frame {
    /// The element `id` from `x1` to `x2` (m, world axes); refuses coincident nodes and a
    /// reference vector parallel to the axis (see [`local_axes`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        id: ElementId,
        x1: &Vector3<f64>,
        x2: &Vector3<f64>,
        reference: Option<Vector3<f64>>,
        section: Section,
        material: Material,
        theory: BeamTheory,
    ) -> Result<Self, StructureError> {
        let (length, rotation) =
            local_axes(x1, x2, reference).map_err(|r| StructureError::element(id, r))?;
        let (phi_y, phi_z) = match (theory, section.shear_coefficient(material.nu)) {
            (BeamTheory::Timoshenko, Some(kappa)) => {
                let gas = kappa * material.shear_modulus() * section.area() * length * length;
                (
                    12.0 * material.e * section.iz() / gas,
                    12.0 * material.e * section.iy() / gas,
                )
            }
            _ => (0.0, 0.0),
        };
        Ok(Frame {
            length,
            rotation,
            section,
            material,
            phi_y,
            phi_z,
        })
    }

    /// Λ = blockdiag(R, R, R, R): local = Λ · world for the 12 end freedoms.
    pub fn transformation(&self) -> Matrix12 {
        let mut t = Matrix12::zeros();
        for b in 0..4 {
            t.fixed_view_mut::<3, 3>(3 * b, 3 * b)
                .copy_from(&self.rotation);
        }
        t
    }

    /// Total mass ρ A L (kg).
    pub fn mass(&self) -> f64 {
        self.material.rho * self.section.area() * self.length
    }

    /// The 12×12 stiffness in local axes.
    pub fn local_stiffness(&self) -> Matrix12 {
        let (e, g, l) = (self.material.e, self.material.shear_modulus(), self.length);
        let s = &self.section;
        let mut k = Matrix12::zeros();
        let axial = e * s.area() / l;
        let torsion = g * s.torsion_constant() / l;
        place2(&mut k, [0, 6], axial);
        place2(&mut k, [3, 9], torsion);
        place4(
            &mut k,
            [1, 5, 7, 11],
            &bending(e * s.iz(), l, self.phi_y),
            false,
        );
        place4(
            &mut k,
            [2, 4, 8, 10],
            &bending(e * s.iy(), l, self.phi_z),
            true,
        );
        k
    }

    /// The 12×12 consistent mass in local axes (translational and rotary inertia).
    pub fn local_mass(&self) -> Matrix12 {
        let (rho, l) = (self.material.rho, self.length);
        let s = &self.section;
        let m = rho * s.area() * l;
        let mut out = Matrix12::zeros();
        // Axial and torsional: linear shape functions, ∫ρA N Nᵀ = ρAL/6 [2 1; 1 2].
        place2_mass(&mut out, [0, 6], m / 6.0);
        place2_mass(&mut out, [3, 9], rho * s.polar_moment() * l / 6.0);
        let xy = translational(m, l, self.phi_y) + rotary(rho * s.iz(), l, self.phi_y);
        let xz = translational(m, l, self.phi_z) + rotary(rho * s.iy(), l, self.phi_z);
        place4(&mut out, [1, 5, 7, 11], &xy, false);
        place4(&mut out, [2, 4, 8, 10], &xz, true);
        out
    }

    /// The 12×12 geometric stiffness in local axes of an axial force `p` (N, tension
    /// positive), constant along the element: the second variation of p/2 ∫ (u'² + v'² + w'² +
    /// (I_p/A) θₓ'²) dx with the cubic Hermite bending and linear axial and torsion shape
    /// functions — the consistent geometric stiffness of McGuire, Gallagher & Ziemian (2000,
    /// *Matrix Structural Analysis*, 2nd ed., eq. 9.18) with its end-moment terms dropped. The torsional term is the Wagner effect of a doubly symmetric
    /// section (I_p/A = r₀²). The bending terms are the Euler–Bernoulli ones also for a
    /// Timoshenko element: shear lowers the critical load through its stiffness, K, only.
    pub fn local_geometric_stiffness(&self, p: f64) -> Matrix12 {
        let l = self.length;
        let s = &self.section;
        let mut k = Matrix12::zeros();
        place2(&mut k, [0, 6], p / l);
        place2(&mut k, [3, 9], p * s.polar_moment() / (s.area() * l));
        let c = p / (30.0 * l);
        let plane = c * Matrix4::new(
            36.0,
            3.0 * l,
            -36.0,
            3.0 * l, //
            3.0 * l,
            4.0 * l * l,
            -3.0 * l,
            -l * l, //
            -36.0,
            -3.0 * l,
            36.0,
            -3.0 * l, //
            3.0 * l,
            -l * l,
            -3.0 * l,
            4.0 * l * l,
        );
        place4(&mut k, [1, 5, 7, 11], &plane, false);
        place4(&mut k, [2, 4, 8, 10], &plane, true);
        k
    }

    /// [`Frame::local_geometric_stiffness`] in world axes.
    pub fn global_geometric_stiffness(&self, p: f64) -> Matrix12 {
        self.to_world(&self.local_geometric_stiffness(p))
    }

    /// [`Frame::local_stiffness`] in world axes.
    pub fn global_stiffness(&self) -> Matrix12 {
        self.to_world(&self.local_stiffness())
    }

    /// [`Frame::local_mass`] (consistent) in world axes.
    pub fn global_mass(&self) -> Matrix12 {
        self.to_world(&self.local_mass())
    }

    /// Λᵀ A Λ for a local matrix A, by its 3×3 blocks (Λ is block diagonal): a quarter of the
    /// work of the 12×12 products, which the assembly of 200,000 elements feels.
    fn to_world(&self, a: &Matrix12) -> Matrix12 {
        let r = &self.rotation;
        let rt = r.transpose();
        let mut out = Matrix12::zeros();
        for i in 0..4 {
            for j in 0..4 {
                let block: Matrix3<f64> = a.fixed_view::<3, 3>(3 * i, 3 * j).into_owned();
                out.fixed_view_mut::<3, 3>(3 * i, 3 * j)
                    .copy_from(&(rt * block * r));
            }
        }
        out
    }

    /// Λ v: twelve end values from world to local axes.
    pub fn to_local(&self, v: &Vector12) -> Vector12 {
        blockwise(&self.rotation, v)
    }

    /// Λᵀ v: twelve end values from local to world axes.
    pub fn from_local(&self, v: &Vector12) -> Vector12 {
        blockwise(&self.rotation.transpose(), v)
    }

    /// Consistent nodal loads (local axes) of a uniform load `q` per unit length given in local
    /// axes. The fixed-end values qL/2 and qL²/12 hold for the Timoshenko element too: its
    /// shape functions integrate to the same values (Friedman & Kosmatka 1993).
    pub fn local_uniform_load(&self, q: &Vector3<f64>) -> Vector12 {
        let l = self.length;
        let mut f = Vector12::zeros();
        f[0] = q.x * l / 2.0;
        f[6] = q.x * l / 2.0;
        f[1] = q.y * l / 2.0;
        f[7] = q.y * l / 2.0;
        f[5] = q.y * l * l / 12.0;
        f[11] = -q.y * l * l / 12.0;
        f[2] = q.z * l / 2.0;
        f[8] = q.z * l / 2.0;
        f[4] = -q.z * l * l / 12.0;
        f[10] = q.z * l * l / 12.0;
        f
    }

    /// Consistent nodal loads in world axes of self-weight under a body acceleration `a`
    /// (m/s², world): the distributed load ρA·a.
    pub fn self_weight(&self, a: &Vector3<f64>) -> Vector12 {
        let q = self.rotation * (a * (self.material.rho * self.section.area()));
        self.from_local(&self.local_uniform_load(&q))
    }

    /// End forces on the element (local axes) of its six independent internal forces
    /// t = (N, T, Mz1, Mz2, My1, My2): axial force (tension positive), torque and the end
    /// moments of each bending plane; the shears follow from the element's own equilibrium.
    /// The columns span the self-equilibrated end forces (orthogonal to rigid motions).
    pub fn basic_forces(&self) -> Matrix12x6 {
        let l = self.length;
        let mut b = Matrix12x6::zeros();
        b[(0, 0)] = -1.0;
        b[(6, 0)] = 1.0;
        b[(3, 1)] = -1.0;
        b[(9, 1)] = 1.0;
        for (col, at) in [(2, 5), (3, 11)] {
            b[(at, col)] = 1.0;
            b[(1, col)] = 1.0 / l;
            b[(7, col)] = -1.0 / l;
        }
        for (col, at) in [(4, 4), (5, 10)] {
            b[(at, col)] = 1.0;
            b[(2, col)] = -1.0 / l;
            b[(8, col)] = 1.0 / l;
        }
        b
    }
}

/// The rotation `r` applied to each of the four 3-vectors of `v`.
fn blockwise(r: &Matrix3<f64>, v: &Vector12) -> Vector12 {
    let mut out = Vector12::zeros();
    for b in 0..4 {
        let part: Vector3<f64> = v.fixed_rows::<3>(3 * b).into_owned();
        out.fixed_rows_mut::<3>(3 * b).copy_from(&(r * part));
    }
    out
}

/// Bending stiffness of one plane, freedoms (v1, θ1, v2, θ2) with θ = dv/dx.
fn bending(ei: f64, l: f64, phi: f64) -> Matrix4<f64> {
    let c = ei / ((1.0 + phi) * l * l * l);
    let (a, b, d) = (6.0 * l, (4.0 + phi) * l * l, (2.0 - phi) * l * l);
    c * Matrix4::new(
        12.0, a, -12.0, a, //
        a, b, -a, d, //
        -12.0, -a, 12.0, -a, //
        a, d, -a, b,
    )
}

/// Translational consistent mass of one bending plane (v1, θ1, v2, θ2), total mass `m`.
fn translational(m: f64, l: f64, p: f64) -> Matrix4<f64> {
    let c = m / ((1.0 + p) * (1.0 + p));
    let m11 = 13.0 / 35.0 + 7.0 * p / 10.0 + p * p / 3.0;
    let m12 = (11.0 / 210.0 + 11.0 * p / 120.0 + p * p / 24.0) * l;
    let m13 = 9.0 / 70.0 + 3.0 * p / 10.0 + p * p / 6.0;
    let m14 = -(13.0 / 420.0 + 3.0 * p / 40.0 + p * p / 24.0) * l;
    let m22 = (1.0 / 105.0 + p / 60.0 + p * p / 120.0) * l * l;
    let m24 = -(1.0 / 140.0 + p / 60.0 + p * p / 120.0) * l * l;
    c * Matrix4::new(
        m11, m12, m13, m14, //
        m12, m22, -m14, m24, //
        m13, -m14, m11, -m12, //
        m14, m24, -m12, m22,
    )
}

/// Rotary inertia of one bending plane (v1, θ1, v2, θ2), `rho_i` = ρI.
fn rotary(rho_i: f64, l: f64, p: f64) -> Matrix4<f64> {
    let c = rho_i / ((1.0 + p) * (1.0 + p) * l);
    let r11 = 6.0 / 5.0;
    let r12 = (1.0 / 10.0 - p / 2.0) * l;
    let r22 = (2.0 / 15.0 + p / 6.0 + p * p / 3.0) * l * l;
    let r24 = (-1.0 / 30.0 - p / 6.0 + p * p / 6.0) * l * l;
    c * Matrix4::new(
        r11, r12, -r11, r12, //
        r12, r22, -r12, r24, //
        -r11, -r12, r11, -r12, //
        r12, r24, -r12, r22,
    )
}

fn place2(k: &mut Matrix12, [i, j]: [usize; 2], v: f64) {
    k[(i, i)] += v;
    k[(j, j)] += v;
    k[(i, j)] -= v;
    k[(j, i)] -= v;
}

fn place2_mass(k: &mut Matrix12, [i, j]: [usize; 2], v: f64) {
    k[(i, i)] += 2.0 * v;
    k[(j, j)] += 2.0 * v;
    k[(i, j)] += v;
    k[(j, i)] += v;
}

/// Scatter a plane's 4×4 (v1, θ1, v2, θ2) into freedoms `idx`; `flip` for the x–z plane where
/// the rotation freedom is −dw/dx.
fn place4(k: &mut Matrix12, idx: [usize; 4], m: &Matrix4<f64>, flip: bool) {
    let sign = |a: usize| if flip && a % 2 == 1 { -1.0 } else { 1.0 };
    for a in 0..4 {
        for b in 0..4 {
            k[(idx[a], idx[b])] += sign(a) * sign(b) * m[(a, b)];
        }
    }
}
