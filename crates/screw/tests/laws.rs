//! Algebraic laws of the screw algebra, written once as generic functions over the scalar and
//! instantiated for `f64` and for `Dual64`.
//!
//! With `Dual64`, every input carries a random tangent (eps part); since each law is an
//! identity in its inputs, it must hold for the derivative parts too, which checks the
//! derivative of every code path — including the series branches at and near θ = 0.
//!
//! Tolerances: real parts |a − b| ≤ 1e-10 (1 + max(|a|, |b|)); derivative parts the same with
//! 1e-9. Inputs have |ω| ≤ 3, |v| ≤ 3, so every quantity compared is O(1)–O(100).
//!
//! The derivative laws at the end (dexp, dexp_inv, second derivatives) are about derivatives
//! themselves, so they take `f64` inputs and compute the derivative with num-dual.

use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};
use num_dual::{Dual2_64, Dual64, HyperDual64};
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngAlgorithm, RngSeed, TestCaseError};
use screwkit_screw::{Scalar, ScrewAxis, Twist, Wrench, dexp, dexp_inv};

const RE_TOL: f64 = 1e-10;
const EPS_TOL: f64 = 1e-9;

/// The RNG seed of every property here: CI runs are deterministic. `PROPTEST_RNG_SEED=<u64>`
/// explores other cases; a failing case is persisted next to this file
/// (`laws.proptest-regressions`, committed) and replayed first on every run.
const SEED: u64 = 0x5c12_e0b2;

fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::with_cases(cases);
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(SEED);
    }
    // The seed means these cases only with this generator.
    c.rng_algorithm = RngAlgorithm::ChaCha;
    c.failure_persistence = Some(Box::new(FileFailurePersistence::WithSource(
        "proptest-regressions",
    )));
    c.source_file = Some(file!());
    c
}

/// A scalar the laws run in: how to build one from a real part and a tangent, and its parts.
trait TestScalar: Scalar {
    fn make(re: f64, eps: f64) -> Self;
    /// Real part first, then derivative parts.
    fn parts(&self) -> Vec<f64>;
}

impl TestScalar for f64 {
    fn make(re: f64, _eps: f64) -> Self {
        re
    }
    fn parts(&self) -> Vec<f64> {
        vec![*self]
    }
}

impl TestScalar for Dual64 {
    fn make(re: f64, eps: f64) -> Self {
        Dual64::new(re, eps)
    }
    fn parts(&self) -> Vec<f64> {
        vec![self.re, self.eps]
    }
}

/// Random real parts and tangents of a 6-vector.
#[derive(Clone, Debug)]
struct Seed6 {
    re: [f64; 6],
    eps: [f64; 6],
}

impl Seed6 {
    fn twist<T: TestScalar>(&self) -> Twist<T> {
        Twist::from_vector(&Vector6::from_fn(|i, _| T::make(self.re[i], self.eps[i])))
    }
    fn wrench<T: TestScalar>(&self) -> Wrench<T> {
        Wrench::from_vector(&Vector6::from_fn(|i, _| T::make(self.re[i], self.eps[i])))
    }
    fn real(&self) -> Twist<f64> {
        Twist::from_vector(&Vector6::from(self.re))
    }
}

fn unit_dir() -> impl Strategy<Value = [f64; 3]> {
    (-1.0..1.0f64, 0.0..std::f64::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    })
}

fn box3(h: f64) -> impl Strategy<Value = [f64; 3]> {
    [-h..h, -h..h, -h..h]
}

fn tangent() -> impl Strategy<Value = [f64; 6]> {
    [
        -1.0..1.0f64,
        -1.0..1.0,
        -1.0..1.0,
        -1.0..1.0,
        -1.0..1.0,
        -1.0..1.0,
    ]
}

fn seed(w: [f64; 3], v: [f64; 3], eps: [f64; 6]) -> Seed6 {
    Seed6 {
        re: [w[0], w[1], w[2], v[0], v[1], v[2]],
        eps,
    }
}

/// Twists with rotation angle in [0, 3], plus near-zero, exactly-zero-rotation and exactly
/// zero twists (the latter still with random tangents).
fn twist_seed() -> impl Strategy<Value = Seed6> {
    prop_oneof![
        6 => (unit_dir(), 0.0..3.0f64, box3(3.0), tangent())
            .prop_map(|(d, a, v, e)| seed(d.map(|x| x * a), v, e)),
        2 => (unit_dir(), -14.0..0.0f64, box3(3.0), tangent())
            .prop_map(|(d, k, v, e)| seed(d.map(|x| x * 10f64.powf(k)), v, e)),
        1 => (box3(3.0), tangent()).prop_map(|(v, e)| seed([0.0; 3], v, e)),
        1 => tangent().prop_map(|e| seed([0.0; 3], [0.0; 3], e)),
    ]
}

/// Twists whose screw axis is well-conditioned: |ω| ≥ 1e-2, or ω exactly zero.
fn screw_seed() -> impl Strategy<Value = Seed6> {
    prop_oneof![
        4 => (unit_dir(), 0.01..3.0f64, box3(3.0), tangent())
            .prop_map(|(d, a, v, e)| seed(d.map(|x| x * a), v, e)),
        1 => (box3(3.0), tangent()).prop_map(|(v, e)| {
            // The decomposition jumps at ω = 0, so ω has no tangent there.
            seed([0.0; 3], v, [0.0, 0.0, 0.0, e[3], e[4], e[5]])
        }),
        1 => Just(seed([0.0; 3], [0.0; 3], [0.0; 6])),
    ]
}

fn wrench_seed() -> impl Strategy<Value = Seed6> {
    (box3(3.0), box3(3.0), tangent()).prop_map(|(f, m, e)| seed(f, m, e))
}

fn close_slices<T: TestScalar>(what: &str, a: &[T], b: &[T]) -> Result<(), TestCaseError> {
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for (p, (xp, yp)) in x.parts().iter().zip(y.parts()).enumerate() {
            let tol = if p == 0 { RE_TOL } else { EPS_TOL } * (1.0 + xp.abs().max(yp.abs()));
            prop_assert!(
                (xp - yp).abs() <= tol,
                "{what}: entry {k}, part {p}: {xp} vs {yp} (diff {:e})",
                (xp - yp).abs()
            );
        }
    }
    Ok(())
}

fn close_twist<T: TestScalar>(what: &str, a: &Twist<T>, b: &Twist<T>) -> Result<(), TestCaseError> {
    close_slices(what, a.to_vector().as_slice(), b.to_vector().as_slice())
}

fn close_mat6<T: TestScalar>(
    what: &str,
    a: &Matrix6<T>,
    b: &Matrix6<T>,
) -> Result<(), TestCaseError> {
    close_slices(what, a.as_slice(), b.as_slice())
}

fn close_mat4<T: TestScalar>(
    what: &str,
    a: &Matrix4<T>,
    b: &Matrix4<T>,
) -> Result<(), TestCaseError> {
    close_slices(what, a.as_slice(), b.as_slice())
}

fn close_scalar<T: TestScalar>(what: &str, a: T, b: T) -> Result<(), TestCaseError> {
    close_slices(what, &[a], &[b])
}

// ---------------------------------------------------------------------------------------
// The laws, generic over the scalar.

fn law_exp_log_round_trip<T: TestScalar>(s: &Seed6) -> Result<(), TestCaseError> {
    let xi = s.twist::<T>();
    let g = xi.exp();
    close_twist("log(exp ξ)", &g.log(), &xi)?;
    close_mat4(
        "exp(log g)",
        &g.log().exp().to_homogeneous(),
        &g.to_homogeneous(),
    )?;
    // The rotation must stay orthonormal, in value and tangent.
    let rtr = g.rotation.transpose() * g.rotation;
    let id = nalgebra::Matrix3::<T>::identity();
    close_slices("RᵀR", rtr.as_slice(), id.as_slice())
}

fn law_adjoint_homomorphism<T: TestScalar>(a: &Seed6, b: &Seed6) -> Result<(), TestCaseError> {
    let (g, h) = (a.twist::<T>().exp(), b.twist::<T>().exp());
    close_mat6("Ad(gh)", &(g * h).adjoint(), &(g.adjoint() * h.adjoint()))
}

fn law_adjoint_preserves_bracket<T: TestScalar>(
    a: &Seed6,
    x: &Seed6,
    y: &Seed6,
) -> Result<(), TestCaseError> {
    let g = a.twist::<T>().exp();
    let (x, y) = (x.twist::<T>(), y.twist::<T>());
    close_twist(
        "Ad[X,Y]",
        &g.act_twist(&x.bracket(&y)),
        &g.act_twist(&x).bracket(&g.act_twist(&y)),
    )
}

fn law_jacobi<T: TestScalar>(x: &Seed6, y: &Seed6, z: &Seed6) -> Result<(), TestCaseError> {
    let (x, y, z) = (x.twist::<T>(), y.twist::<T>(), z.twist::<T>());
    let sum = x.bracket(&y.bracket(&z)) + y.bracket(&z.bracket(&x)) + z.bracket(&x.bracket(&y));
    close_twist("Jacobi", &sum, &Twist::zero())
}

fn law_bracket_antisymmetric_and_matches_ad<T: TestScalar>(
    x: &Seed6,
    y: &Seed6,
) -> Result<(), TestCaseError> {
    let (x, y) = (x.twist::<T>(), y.twist::<T>());
    close_twist("[X,Y] = −[Y,X]", &x.bracket(&y), &-y.bracket(&x))?;
    close_twist(
        "ad_X Y",
        &Twist::from_vector(&(x.ad_matrix() * y.to_vector())),
        &x.bracket(&y),
    )?;
    // The bracket is the matrix commutator of the 4×4 forms.
    let (xh, yh) = (x.hat(), y.hat());
    close_mat4("[X̂,Ŷ]", &x.bracket(&y).hat(), &(xh * yh - yh * xh))
}

fn law_invariant_products<T: TestScalar>(
    a: &Seed6,
    x: &Seed6,
    y: &Seed6,
    f: &Seed6,
) -> Result<(), TestCaseError> {
    let g = a.twist::<T>().exp();
    let (x, y, f) = (x.twist::<T>(), y.twist::<T>(), f.wrench::<T>());
    let (gx, gy, gf) = (g.act_twist(&x), g.act_twist(&y), g.act_wrench(&f));
    close_scalar(
        "reciprocal product",
        gx.reciprocal_product(&gy),
        x.reciprocal_product(&y),
    )?;
    close_scalar("pairing", gx.pairing(&gf), x.pairing(&f))?;
    close_scalar("pairing symmetric", gf.pairing(&gx), x.pairing(&f))?;
    // Wrench–wrench reciprocal product: a wrench (f; m) is a twist-shaped (ω; v) = (f; m) under
    // the coadjoint action, so it is invariant too.
    let f2 = Wrench::new(y.v, y.w);
    close_scalar(
        "wrench reciprocal product",
        gf.reciprocal_product(&g.act_wrench(&f2)),
        f.reciprocal_product(&f2),
    )
}

fn law_actions_match_matrices<T: TestScalar>(
    a: &Seed6,
    x: &Seed6,
    f: &Seed6,
) -> Result<(), TestCaseError> {
    let g = a.twist::<T>().exp();
    let (x, f) = (x.twist::<T>(), f.wrench::<T>());
    close_twist(
        "act_twist = Ad·ξ",
        &g.act_twist(&x),
        &Twist::from_vector(&(g.adjoint() * x.to_vector())),
    )?;
    // Ad_g^{-T} acts on wrenches written in the twist-dual order [m; f].
    let mf = |w: &Wrench<T>| Vector6::from_fn(|i, _| if i < 3 { w.m[i] } else { w.f[i - 3] });
    let want = g.adjoint_inverse().transpose() * mf(&f);
    close_slices(
        "act_wrench = Ad⁻ᵀ·F",
        mf(&g.act_wrench(&f)).as_slice(),
        want.as_slice(),
    )?;
    close_mat6(
        "Ad⁻¹·Ad",
        &(g.adjoint_inverse() * g.adjoint()),
        &Matrix6::identity(),
    )?;
    close_mat6("Ad(g⁻¹)", &g.inverse().adjoint(), &g.adjoint_inverse())?;
    // g ξ̂ g⁻¹ = (Ad_g ξ)^, the definition of Ad.
    let gh = g.to_homogeneous();
    let conj = gh * x.hat() * g.inverse().to_homogeneous();
    close_mat4("g ξ̂ g⁻¹", &g.act_twist(&x).hat(), &conj)
}

fn law_screw_round_trip<T: TestScalar>(s: &Seed6) -> Result<(), TestCaseError> {
    let xi = s.twist::<T>();
    let axis = xi.screw_axis();
    close_twist("screw_axis → to_twist", &axis.to_twist(), &xi)?;
    match axis {
        ScrewAxis::Screw {
            direction,
            point,
            pitch,
            magnitude,
        } => {
            close_twist(
                "from_screw",
                &Twist::from_screw(&point, &direction, pitch, magnitude),
                &xi,
            )?;
            // The point is on the axis and closest to the origin: perpendicular to it.
            close_scalar("point ⟂ axis", point.dot(&direction), T::zero())?;
            close_scalar("|direction|", direction.dot(&direction), T::one())?;
        }
        ScrewAxis::Translation {
            direction,
            magnitude,
        } => {
            prop_assert!(s.re[0..3] == [0.0; 3]);
            close_twist(
                "prismatic",
                &Twist::prismatic(&direction).scale(magnitude),
                &xi,
            )?;
        }
        ScrewAxis::Zero => prop_assert_eq!(s.re, [0.0; 6]),
    }
    Ok(())
}

fn law_dexp_inv<T: TestScalar>(s: &Seed6) -> Result<(), TestCaseError> {
    let xi = s.twist::<T>();
    close_mat6(
        "dexp_inv·dexp",
        &(dexp_inv(&xi) * dexp(&xi)),
        &Matrix6::identity(),
    )
}

macro_rules! laws_for {
    ($module:ident, $t:ty) => {
        mod $module {
            use super::*;

            proptest! {
                #![proptest_config(config(256))]

                #[test]
                fn exp_log_round_trip(s in twist_seed()) {
                    law_exp_log_round_trip::<$t>(&s)?;
                }

                #[test]
                fn adjoint_is_a_homomorphism(a in twist_seed(), b in twist_seed()) {
                    law_adjoint_homomorphism::<$t>(&a, &b)?;
                }

                #[test]
                fn adjoint_preserves_the_bracket(
                    a in twist_seed(), x in twist_seed(), y in twist_seed()
                ) {
                    law_adjoint_preserves_bracket::<$t>(&a, &x, &y)?;
                }

                #[test]
                fn jacobi_identity(x in twist_seed(), y in twist_seed(), z in twist_seed()) {
                    law_jacobi::<$t>(&x, &y, &z)?;
                }

                #[test]
                fn bracket_is_antisymmetric_and_is_ad(x in twist_seed(), y in twist_seed()) {
                    law_bracket_antisymmetric_and_matches_ad::<$t>(&x, &y)?;
                }

                #[test]
                fn products_are_invariant_under_ad(
                    a in twist_seed(), x in twist_seed(), y in twist_seed(), f in wrench_seed()
                ) {
                    law_invariant_products::<$t>(&a, &x, &y, &f)?;
                }

                #[test]
                fn actions_match_their_matrices(
                    a in twist_seed(), x in twist_seed(), f in wrench_seed()
                ) {
                    law_actions_match_matrices::<$t>(&a, &x, &f)?;
                }

                #[test]
                fn screw_axis_round_trip(s in screw_seed()) {
                    law_screw_round_trip::<$t>(&s)?;
                }

                #[test]
                fn dexp_inv_inverts_dexp(s in twist_seed()) {
                    law_dexp_inv::<$t>(&s)?;
                }
            }
        }
    };
}

laws_for!(f64_laws, f64);
laws_for!(dual_laws, Dual64);

// ---------------------------------------------------------------------------------------
// Derivative laws: num-dual differentiates our exp/log; the analytic Jacobians must agree.

fn dual_twist(re: &Twist<f64>, eps: &Twist<f64>) -> Twist<Dual64> {
    let (r, e) = (re.to_vector(), eps.to_vector());
    Twist::from_vector(&Vector6::from_fn(|i, _| Dual64::new(r[i], e[i])))
}

fn eps4(m: &Matrix4<Dual64>) -> Matrix4<f64> {
    m.map(|x| x.eps)
}

fn close_f64(what: &str, a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        prop_assert!(
            (x - y).abs() <= tol * (1.0 + x.abs().max(y.abs())),
            "{what}: entry {k}: {x} vs {y}"
        );
    }
    Ok(())
}

/// d/dt exp(ξ0 + t ξ1) at t = 0 equals (dexp(ξ0) ξ1)^ · exp(ξ0).
fn law_dexp_is_the_derivative(x0: &Twist<f64>, x1: &Twist<f64>) -> Result<(), TestCaseError> {
    let by_dual = eps4(&dual_twist(x0, x1).exp().to_homogeneous());
    let spatial = Twist::from_vector(&(dexp(x0) * x1.to_vector()));
    let analytic = spatial.hat() * x0.exp().to_homogeneous();
    close_f64("d exp", by_dual.as_slice(), analytic.as_slice(), 1e-10)
}

/// d/dt log(exp(t η) exp(ξ0)) at t = 0 equals dexp_inv(ξ0) η (|ω0| < π).
fn law_dexp_inv_is_the_log_derivative(
    x0: &Twist<f64>,
    eta: &Twist<f64>,
) -> Result<(), TestCaseError> {
    let g0 = x0.exp().map(Dual64::from);
    let g = dual_twist(&Twist::zero(), eta).exp() * g0;
    let by_dual = g.log().to_vector().map(|x| x.eps);
    let analytic = dexp_inv(x0) * eta.to_vector();
    close_f64("d log", by_dual.as_slice(), analytic.as_slice(), 1e-9)
}

/// d²/dt² exp(t ξ) = ξ̂² exp(t ξ), with Dual2_64.
fn law_second_derivative(xi: &Twist<f64>, t: f64) -> Result<(), TestCaseError> {
    let tt = Dual2_64::new(t, 1.0, 0.0);
    let e = xi.map(|x| Dual2_64::from(x) * tt).exp().to_homogeneous();
    let got = e.map(|x| x.v2);
    let h = xi.hat();
    let want = h * h * xi.scale(t).exp().to_homogeneous();
    close_f64("d² exp", got.as_slice(), want.as_slice(), 1e-10)?;
    close_f64(
        "d exp",
        e.map(|x| x.v1).as_slice(),
        (h * xi.scale(t).exp().to_homogeneous()).as_slice(),
        1e-10,
    )
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn dexp_is_the_derivative_of_exp(a in twist_seed(), b in twist_seed()) {
        law_dexp_is_the_derivative(&a.real(), &Twist::from_vector(&Vector6::from(b.eps)))?;
    }

    #[test]
    fn dexp_inv_is_the_derivative_of_log(a in twist_seed(), b in twist_seed()) {
        law_dexp_inv_is_the_log_derivative(&a.real(), &Twist::from_vector(&Vector6::from(b.eps)))?;
    }

    #[test]
    fn second_derivative_of_exp(a in twist_seed(), t in prop_oneof![Just(0.0), -1.0..1.0f64]) {
        law_second_derivative(&a.real(), t)?;
    }
}

// ---------------------------------------------------------------------------------------
// Exactly θ = 0: the derivative parts must be finite and exact (no sqrt(0) anywhere).

fn xi1() -> Twist<f64> {
    Twist::new(Vector3::new(0.3, -1.2, 0.7), Vector3::new(2.0, 0.5, -1.5))
}

fn assert_exact(what: &str, got: &[f64], want: &[f64]) {
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(g.is_finite(), "{what}: entry {k} is {g}");
        assert!((g - w).abs() <= 1e-15, "{what}: entry {k}: {g} vs {w}");
    }
}

#[test]
fn exp_derivative_at_exactly_zero_is_the_hat() {
    // d/dt exp(t ξ1) at t = 0 is ξ̂1.
    let e = dual_twist(&Twist::zero(), &xi1()).exp().to_homogeneous();
    assert_exact("d exp(0)", eps4(&e).as_slice(), xi1().hat().as_slice());
    assert_exact(
        "exp(0)",
        e.map(|x| x.re).as_slice(),
        Matrix4::identity().as_slice(),
    );
}

#[test]
fn exp_derivative_at_zero_rotation_with_translation() {
    // ξ0 = (0; v0): exp(ξ0 + tξ1)' = (dexp(ξ0) ξ1)^ exp(ξ0); dexp(0; v0) = I + ad(0;v0)/2.
    let x0 = Twist::new(Vector3::zeros(), Vector3::new(1.0, -2.0, 0.5));
    let got = eps4(&dual_twist(&x0, &xi1()).exp().to_homogeneous());
    let j = Matrix6::identity() + x0.ad_matrix() * 0.5;
    let want = Twist::from_vector(&(j * xi1().to_vector())).hat() * x0.exp().to_homogeneous();
    assert_exact("d exp(0; v)", got.as_slice(), want.as_slice());
}

#[test]
fn log_derivative_at_exactly_identity_is_the_tangent() {
    let g = dual_twist(&Twist::zero(), &xi1()).exp();
    let l = g.log().to_vector();
    assert_exact(
        "d log(I)",
        l.map(|x| x.eps).as_slice(),
        xi1().to_vector().as_slice(),
    );
    assert_exact("log(I)", l.map(|x| x.re).as_slice(), &[0.0; 6]);
}

#[test]
fn dexp_derivative_at_exactly_zero_is_half_ad() {
    // dexp(ξ) = I + ad_ξ/2 + O(ξ²), so d/dt dexp(t ξ1) at 0 = ad_ξ1 / 2.
    let j = dexp(&dual_twist(&Twist::zero(), &xi1()));
    let want = xi1().ad_matrix() * 0.5;
    assert_exact("d dexp(0)", j.map(|x| x.eps).as_slice(), want.as_slice());
    let ji = dexp_inv(&dual_twist(&Twist::zero(), &xi1()));
    assert_exact(
        "d dexp_inv(0)",
        ji.map(|x| x.eps).as_slice(),
        (-want).as_slice(),
    );
}

#[test]
fn mixed_second_derivative_at_zero_with_hyperdual() {
    // exp(s X̂ + t Ŷ) = I + sX̂ + tŶ + (sX̂ + tŶ)²/2 + …, so ∂²/∂s∂t at 0 = (X̂Ŷ + ŶX̂)/2.
    let x = xi1();
    let y = Twist::new(Vector3::new(-0.4, 0.1, 0.9), Vector3::new(0.2, 1.0, 0.3));
    let (xv, yv) = (x.to_vector(), y.to_vector());
    let xi = Twist::from_vector(&Vector6::from_fn(|i, _| {
        HyperDual64::new(0.0, xv[i], yv[i], 0.0)
    }));
    let e = xi.exp().to_homogeneous();
    let want = (x.hat() * y.hat() + y.hat() * x.hat()) * 0.5;
    assert_exact(
        "∂s∂t exp",
        e.map(|v| v.eps1eps2).as_slice(),
        want.as_slice(),
    );
    assert_exact("∂s exp", e.map(|v| v.eps1).as_slice(), x.hat().as_slice());
    assert_exact("∂t exp", e.map(|v| v.eps2).as_slice(), y.hat().as_slice());
}

#[test]
fn second_derivative_at_exactly_zero_with_dual2() {
    let x = xi1();
    let xi = x.map(|c| Dual2_64::new(0.0, c, 0.0));
    let e = xi.exp().to_homogeneous();
    assert_exact(
        "d² exp(0)",
        e.map(|v| v.v2).as_slice(),
        (x.hat() * x.hat()).as_slice(),
    );
}
