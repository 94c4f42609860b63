//! Element matrices against laws any correct frame element obeys, each derived independently
//! of the formulas in the code: rigid motions carry no force, rigid translation gives the
//! element's total mass and rigid rotation its exact rotary inertia, the consistent load of a
//! body acceleration is M times the rigid translation, and the basic forces are self-equilibrated.

use nalgebra::Vector3;
use screwkit_structure::element::{Frame, Vector12};
use screwkit_structure::{BeamTheory, ElementId, Material, Section};

fn frame(theory: BeamTheory) -> Frame {
    // An oblique, stubby tube so that the rotation and the shear terms both matter (Φ ≈ 0.3).
    Frame::new(
        ElementId(0),
        &Vector3::new(0.1, -0.2, 0.3),
        &Vector3::new(0.15, -0.17, 0.35),
        Some(Vector3::new(0.3, 1.0, -0.2)),
        Section::tube(0.04, 0.004).unwrap(),
        Material::named("al7075-t6").unwrap(),
        theory,
    )
    .unwrap()
}

/// The 12 end freedoms of a rigid motion with translation `t` at the origin and rotation `w`.
fn rigid(f: &Frame, x1: Vector3<f64>, t: Vector3<f64>, w: Vector3<f64>) -> Vector12 {
    let x2 = x1 + f.rotation.row(0).transpose() * f.length;
    let (u1, u2) = (t + w.cross(&x1), t + w.cross(&x2));
    Vector12::from_column_slice(&[
        u1.x, u1.y, u1.z, w.x, w.y, w.z, u2.x, u2.y, u2.z, w.x, w.y, w.z,
    ])
}

#[test]
fn rigid_motions_are_stress_free_and_carry_the_exact_inertia() {
    for theory in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
        let f = frame(theory);
        let x1 = Vector3::new(0.1, -0.2, 0.3);
        let k = f.global_stiffness();
        let m = f.global_mass();
        let scale = k.amax();
        for (t, w) in [
            (Vector3::new(1.0, -2.0, 0.5), Vector3::zeros()),
            (Vector3::zeros(), Vector3::new(0.3, 0.7, -1.1)),
        ] {
            let u = rigid(&f, x1, t, w);
            assert!((k * u).amax() < 1e-10 * scale * u.amax(), "{theory:?}");
        }
        // Rigid translation: uᵀ M u = (ρAL) |t|².
        let t = Vector3::new(0.2, -0.4, 0.9);
        let u = rigid(&f, x1, t, Vector3::zeros());
        let mass = f.material.rho * f.section.area() * f.length;
        let ke = (u.transpose() * m * u)[0];
        assert!(
            (ke - mass * t.norm_squared()).abs() < 1e-12 * mass,
            "{theory:?}"
        );
        // Rigid rotation about the local y axis through node 1 (a bending rotation): exact
        // kinetic energy ∫ρA x² dx + ρIy L = ρA L³/3 + ρ Iy L per unit ω² (Iy = Iz for a tube).
        let ey = f.rotation.row(1).transpose();
        let u = rigid(&f, x1, -ey.cross(&x1), ey);
        let expected = f.material.rho
            * (f.section.area() * f.length.powi(3) / 3.0 + f.section.iy() * f.length);
        let got = (u.transpose() * m * u)[0];
        assert!(
            (got - expected).abs() < 1e-12 * expected,
            "{theory:?}: {got} vs {expected}"
        );
        // Self-weight consistent load = M · (unit rigid translation along a) for any a, because
        // the shape functions reproduce a rigid translation exactly.
        let a = Vector3::new(0.0, -3.0, -9.8);
        let u = rigid(&f, x1, a, Vector3::zeros());
        let diff = (m * u - f.self_weight(&a)).amax();
        assert!(diff < 1e-12 * mass * a.norm(), "{theory:?}: {diff}");
    }
}

#[test]
fn basic_forces_are_self_equilibrated_and_span_the_stiffness() {
    let f = frame(BeamTheory::Timoshenko);
    let b = f.basic_forces();
    // Zero virtual work in every rigid motion of the element (local axes, node 1 at origin).
    let l = f.length;
    for i in 0..6 {
        let mut r = Vector12::zeros();
        if i < 3 {
            r[i] = 1.0;
            r[6 + i] = 1.0;
        } else {
            let mut w = Vector3::zeros();
            w[i - 3] = 1.0;
            let u2 = w.cross(&Vector3::new(l, 0.0, 0.0));
            r[i] = 1.0;
            r[6 + i] = 1.0;
            r[6] += u2.x;
            r[7] += u2.y;
            r[8] += u2.z;
        }
        assert!((r.transpose() * b).amax() < 1e-12, "rigid motion {i}");
    }
    // The stiffness maps into the same six-dimensional space: rank [B K] = 6.
    let k = f.local_stiffness() / f.local_stiffness().amax();
    let joined =
        nalgebra::DMatrix::from_fn(12, 18, |i, j| if j < 6 { b[(i, j)] } else { k[(i, j - 6)] });
    let s = joined.singular_values();
    let rank = s.iter().filter(|&&x| x > 1e-10 * s.max()).count();
    assert_eq!(rank, 6);
}

#[test]
fn euler_bernoulli_stiffness_is_the_textbook_matrix() {
    // Przemieniecki (1968) eq. 5.116 at Φ = 0: bending terms 12EI/L³, 6EI/L², 4EI/L, 2EI/L;
    // axial EA/L, torsion GJ/L, read off independently here.
    let f = frame(BeamTheory::EulerBernoulli);
    let k = f.local_stiffness();
    let (e, g, l) = (f.material.e, f.material.shear_modulus(), f.length);
    let (a, i, j) = (
        f.section.area(),
        f.section.iy(),
        f.section.torsion_constant(),
    );
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
    assert!(close(k[(0, 0)], e * a / l));
    assert!(close(k[(3, 3)], g * j / l));
    assert!(close(k[(1, 1)], 12.0 * e * i / l.powi(3)));
    assert!(close(k[(1, 5)], 6.0 * e * i / l.powi(2)));
    assert!(close(k[(2, 4)], -6.0 * e * i / l.powi(2)));
    assert!(close(k[(5, 5)], 4.0 * e * i / l));
    assert!(close(k[(5, 11)], 2.0 * e * i / l));
    // Timoshenko: the transverse term falls by 1/(1+Φ), Φ = 12EI/(κGAL²).
    let t = frame(BeamTheory::Timoshenko);
    let kappa = t.section.shear_coefficient(t.material.nu).unwrap();
    let phi = 12.0 * e * i / (kappa * g * a * l * l);
    assert!(close(
        t.local_stiffness()[(1, 1)],
        12.0 * e * i / (l.powi(3) * (1.0 + phi))
    ));
}

#[test]
fn timoshenko_matrices_are_the_integrals_of_their_shape_functions() {
    // Second method: Gauss quadrature of the interdependent (exact static) shape functions of
    // Friedman & Kosmatka (1993, Computers & Structures 47, 473, eqs. 13–14), ξ = x/L:
    //   N_w = [2ξ³−3ξ²−Φξ+1+Φ, L(ξ³−(2+Φ/2)ξ²+(1+Φ/2)ξ), −(2ξ³−3ξ²−Φξ), L(ξ³−(1−Φ/2)ξ²−(Φ/2)ξ)]/(1+Φ)
    //   N_ψ = [6(ξ²−ξ)/L, 3ξ²−(4+Φ)ξ+1+Φ, −6(ξ²−ξ)/L, 3ξ²−(2−Φ)ξ]/(1+Φ)
    // M = ∫ρA N_wᵀN_w + ρI N_ψᵀN_ψ dx and K = ∫EI N_ψ'ᵀN_ψ' + κGA (N_w'−N_ψ)ᵀ(N_w'−N_ψ) dx,
    // compared with the x–y bending block (v1, θz1, v2, θz2) of the element's local matrices.
    let f = frame(BeamTheory::Timoshenko);
    let (l, p) = (f.length, f.phi_y);
    assert!(p > 0.1, "a stubby element, Φ = {p}");
    let (e, g) = (f.material.e, f.material.shear_modulus());
    let (a, iz, rho) = (f.section.area(), f.section.iz(), f.material.rho);
    let kappa = f.section.shear_coefficient(f.material.nu).unwrap();
    let c = 1.0 / (1.0 + p);
    let nw = |x: f64| {
        [
            c * (2.0 * x.powi(3) - 3.0 * x * x - p * x + 1.0 + p),
            c * l * (x.powi(3) - (2.0 + p / 2.0) * x * x + (1.0 + p / 2.0) * x),
            -c * (2.0 * x.powi(3) - 3.0 * x * x - p * x),
            c * l * (x.powi(3) - (1.0 - p / 2.0) * x * x - (p / 2.0) * x),
        ]
    };
    let dnw = |x: f64| {
        [
            c * (6.0 * x * x - 6.0 * x - p) / l,
            c * (3.0 * x * x - 2.0 * (2.0 + p / 2.0) * x + 1.0 + p / 2.0),
            -c * (6.0 * x * x - 6.0 * x - p) / l,
            c * (3.0 * x * x - 2.0 * (1.0 - p / 2.0) * x - p / 2.0),
        ]
    };
    let npsi = |x: f64| {
        [
            c * 6.0 * (x * x - x) / l,
            c * (3.0 * x * x - (4.0 + p) * x + 1.0 + p),
            -c * 6.0 * (x * x - x) / l,
            c * (3.0 * x * x - (2.0 - p) * x),
        ]
    };
    let dnpsi = |x: f64| {
        [
            c * 6.0 * (2.0 * x - 1.0) / (l * l),
            c * (6.0 * x - (4.0 + p)) / l,
            -c * 6.0 * (2.0 * x - 1.0) / (l * l),
            c * (6.0 * x - (2.0 - p)) / l,
        ]
    };
    // 4-point Gauss–Legendre on [0, 1]: exact for degree 7 (the integrands are degree ≤ 6).
    let (gx, gw) = (
        [0.3399810435848563, 0.8611363115940526],
        [0.6521451548625461, 0.3478548451374538],
    );
    let mut m = [[0.0; 4]; 4];
    let mut k = [[0.0; 4]; 4];
    for (xi, wi) in gx.iter().zip(gw) {
        for x in [0.5 - xi / 2.0, 0.5 + xi / 2.0] {
            let w = wi / 2.0 * l;
            let (a1, b1, c1, d1) = (nw(x), npsi(x), dnw(x), dnpsi(x));
            for i in 0..4 {
                for j in 0..4 {
                    m[i][j] += w * (rho * a * a1[i] * a1[j] + rho * iz * b1[i] * b1[j]);
                    k[i][j] += w
                        * (e * iz * d1[i] * d1[j]
                            + kappa * g * a * (c1[i] - b1[i]) * (c1[j] - b1[j]));
                }
            }
        }
    }
    let (lm, lk) = (f.local_mass(), f.local_stiffness());
    let idx = [1, 5, 7, 11];
    for i in 0..4 {
        for j in 0..4 {
            let (mi, ki) = (lm[(idx[i], idx[j])], lk[(idx[i], idx[j])]);
            assert!(
                (mi - m[i][j]).abs() < 1e-12 * lm.amax(),
                "M[{i}][{j}]: {mi} vs {}",
                m[i][j]
            );
            assert!(
                (ki - k[i][j]).abs() < 1e-10 * lk.amax(),
                "K[{i}][{j}]: {ki} vs {}",
                k[i][j]
            );
        }
    }
}
