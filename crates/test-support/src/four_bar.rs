//! The planar four-bar in closed form: position by elementary geometry, velocity and
//! acceleration by differentiating that geometry exactly with dual numbers. No screws and no
//! loop equations, so it is a truth independent of the solver (Norton, "Design of Machinery",
//! ch. 4, the open assembly).
//!
//! # Derivation
//!
//! Ground pivots O2 = (0, 0) and O4 = (d, 0); crank O2A = a, coupler AB = b, rocker O4B = c;
//! the coupler point P at distance p from A and angle δ from the line A→B. At crank angle θ
//! (from +x):
//!
//! 1. the crank pin is A = a (cos θ, sin θ);
//! 2. the diagonal A→O4 has length e = √((d − Ax)² + Ay²) and direction φ = atan2(−Ay, d − Ax);
//! 3. B closes the triangle A B O4 of sides b, c, e: by the law of cosines the angle at A between
//!    A→O4 and A→B is γ = acos((b² + e² − c²) / (2 b e)). The open (uncrossed) assembly takes
//!    B on the +γ side (the crossed one is −γ), so the coupler's angle is β = φ + γ and
//!    B = A + b (cos β, sin β);
//! 4. the rocker's angle is ψ = atan2(By, Bx − d), and P = A + p (cos(β + δ), sin(β + δ)).
//!
//! The steps are written once, generic over the scalar ([`FourBar::pose`], any `num_dual::DualNum`). Evaluated in
//! second-order dual numbers θ = θ(t) + θ̇ ε₁ + θ̈ ε₂ ([`FourBar::along`]) they return, by the
//! chain rule, x(θ) in the real part, ẋ = x′ θ̇ in the first and ẍ = x″ θ̇² + x′ θ̈ in the second:
//! position, velocity and acceleration, exact to roundoff. With link lengths that are dual
//! numbers too, the same code gives their derivatives in a length (design sensitivities).
//!
//! The triangle exists while |b − c| ≤ e ≤ b + c; a Grashof crank-rocker such as
//! `graphs/four-bar.toml` keeps it for every θ, and γ ∈ (0, π) away from the extremes of e
//! (where acos has an infinite derivative) keeps the derivatives finite.

use num_dual::{Dual2_64, DualNum};

/// Link lengths (m) and the coupler point of a planar four-bar, in any scalar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar<T> {
    /// Crank O2A.
    pub a: T,
    /// Coupler AB.
    pub b: T,
    /// Rocker O4B.
    pub c: T,
    /// Ground O2O4.
    pub d: T,
    /// Distance of the coupler point P from A.
    pub p: T,
    /// Angle of A→P from A→B (rad).
    pub delta: T,
}

/// Where the four-bar is at one crank angle (each field in the scalar of the evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<T> {
    /// The crank pin A.
    pub a: [T; 2],
    /// The rocker pin B.
    pub b: [T; 2],
    /// The coupler point P.
    pub p: [T; 2],
    /// The coupler's angle β, of A→B from +x.
    pub coupler: T,
    /// The rocker's angle ψ, of O4→B from +x.
    pub rocker: T,
}

impl FourBar<f64> {
    /// `graphs/four-bar.toml`: d = 0.10, a = 0.04, b = 0.12, c = 0.09, p = 0.08, δ = 30°.
    pub const GRAPH: FourBar<f64> = FourBar {
        a: 0.04,
        b: 0.12,
        c: 0.09,
        d: 0.10,
        p: 0.08,
        delta: 30.0 * std::f64::consts::PI / 180.0,
    };

    /// The crank angle of `graphs/four-bar.toml`'s reference configuration (`theta = 60 deg`):
    /// the absolute angle of a displacement `q` of joint O2 is `THETA0 + q`.
    pub const THETA0: f64 = 60.0 * std::f64::consts::PI / 180.0;

    /// The same lengths as constants of another scalar.
    pub fn lift<T: DualNum<Primitive = f64> + Copy>(&self) -> FourBar<T> {
        FourBar {
            a: T::from(self.a),
            b: T::from(self.b),
            c: T::from(self.c),
            d: T::from(self.d),
            p: T::from(self.p),
            delta: T::from(self.delta),
        }
    }

    /// Position (`.re`), velocity (`.v1`) and acceleration (`.v2`) of every quantity of the
    /// pose while the crank passes the absolute angle `theta` at rate `rate` and angular
    /// acceleration `accel`.
    pub fn along(&self, theta: f64, rate: f64, accel: f64) -> Pose<Dual2_64> {
        self.lift::<Dual2_64>()
            .pose(Dual2_64::new(theta, rate, accel))
    }
}

// num-dual's own trait, not screwkit's `Scalar`: it also covers nested duals (a dual number
// in time whose parts are dual in a length), which design sensitivities need.
impl<T: DualNum<Primitive = f64> + Copy> FourBar<T> {
    /// The open assembly at absolute crank angle `theta` (steps 1–4 of the module's derivation).
    pub fn pose(&self, theta: T) -> Pose<T> {
        let two = T::from(2.0);
        let (ax, ay) = (self.a * theta.cos(), self.a * theta.sin());
        let e = ((self.d - ax) * (self.d - ax) + ay * ay).sqrt();
        let phi = (-ay).atan2(self.d - ax);
        let gamma = ((self.b * self.b + e * e - self.c * self.c) / (two * self.b * e)).acos();
        let coupler = phi + gamma;
        let (bx, by) = (ax + self.b * coupler.cos(), ay + self.b * coupler.sin());
        let beta = coupler + self.delta;
        Pose {
            a: [ax, ay],
            b: [bx, by],
            p: [ax + self.p * beta.cos(), ay + self.p * beta.sin()],
            coupler,
            rocker: by.atan2(bx - self.d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each link keeps its length and the coupler point its place on the coupler, at angles
    /// all round: the geometry is closed, not just some formula.
    #[test]
    fn every_pose_closes_the_loop() {
        let l = FourBar::GRAPH;
        for k in 0..36 {
            let s = l.pose(f64::from(k) * 10f64.to_radians());
            let dist = |u: [f64; 2], v: [f64; 2]| (u[0] - v[0]).hypot(u[1] - v[1]);
            assert!((dist([0.0, 0.0], s.a) - l.a).abs() < 1e-15);
            assert!((dist(s.a, s.b) - l.b).abs() < 1e-15);
            assert!((dist(s.b, [l.d, 0.0]) - l.c).abs() < 1e-15);
            assert!((dist(s.a, s.p) - l.p).abs() < 1e-15);
            let ab = (s.b[1] - s.a[1]).atan2(s.b[0] - s.a[0]);
            let ap = (s.p[1] - s.a[1]).atan2(s.p[0] - s.a[0]);
            let turn = (ap - ab - l.delta).rem_euclid(std::f64::consts::TAU);
            assert!(turn.min(std::f64::consts::TAU - turn) < 1e-14);
            assert!((ab - s.coupler).sin().abs() < 1e-14);
        }
        // The open assembly: with the crank along O2→O4 (θ = 0, all of A on the x axis) B is
        // above the axis; the crossed assembly, its mirror image, closes the loop as well.
        let s = l.pose(0.0);
        assert!(s.b[1] > 0.05, "{s:?}");
    }

    /// Lengths as dual numbers too (time outside, a length inside, as for design
    /// sensitivities): the inner dual part of P is d(P)/d(a), against central differences in a
    /// (step 1e-6 m: truncation and roundoff both near 1e-10 of the value).
    #[test]
    fn nested_duals_give_the_derivative_in_a_length() {
        use num_dual::{Dual2, Dual64};
        let l = FourBar::GRAPH;
        let mut ld = l.lift::<Dual2<Dual64>>();
        ld.a = Dual2::from_re(Dual64::new(l.a, 1.0));
        let theta = Dual2::new(Dual64::from(2.0), Dual64::from(1.3), Dual64::from(-0.7));
        let exact = ld.pose(theta).p;
        let h = 1e-6;
        let at = |a: f64| FourBar { a, ..l }.pose(2.0).p;
        let (plus, minus) = (at(l.a + h), at(l.a - h));
        for i in 0..2 {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (exact[i].re.eps - fd).abs() < 1e-8,
                "{i}: {exact:?} vs {fd}"
            );
        }
    }

    /// The dual parts are the time derivatives: central differences of positions along
    /// θ(t) = θ0 + θ̇ t + θ̈ t²/2 (step 1e-4 s: truncation ~1e-8 of the values).
    #[test]
    fn dual_parts_are_the_time_derivatives() {
        let l = FourBar::GRAPH;
        let (theta, rate, accel) = (2.0, 1.3, -0.7);
        let at = |t: f64| l.pose(theta + rate * t + accel * t * t / 2.0);
        let h = 1e-4;
        let s = l.along(theta, rate, accel);
        let (m, z, p) = (at(-h), at(0.0), at(h));
        let fields = |s: &Pose<f64>| [s.a[0], s.a[1], s.b[0], s.b[1], s.p[0], s.p[1], s.rocker];
        let dual = [s.a[0], s.a[1], s.b[0], s.b[1], s.p[0], s.p[1], s.rocker];
        for (i, d) in dual.iter().enumerate() {
            let (m, z, p) = (fields(&m)[i], fields(&z)[i], fields(&p)[i]);
            assert_eq!(d.re, z);
            let scale = d.v1.abs().max(d.v2.abs()).max(1e-3);
            assert!(
                (d.v1 - (p - m) / (2.0 * h)).abs() < 1e-7 * scale,
                "{i}: {d:?}"
            );
            assert!(
                (d.v2 - (p - 2.0 * z + m) / (h * h)).abs() < 1e-5 * scale,
                "{i}: {d:?}"
            );
        }
    }
}
