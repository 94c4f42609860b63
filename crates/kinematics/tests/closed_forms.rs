//! Slider-crank and lazy tongs against their closed forms (elementary geometry, differentiated
//! exactly in time with num-dual), far from the reference configuration.

use num_dual::Dual2_64;
use screwkit_screw::Scalar;
use screwkit_test_support::kinematics;

fn close(got: f64, want: f64, what: &str) {
    let scale = want.abs().max(1e-3);
    assert!(
        (got - want).abs() <= 1e-9 * scale,
        "{what}: {got} vs {want}"
    );
}

/// Offset slider-crank (r = 0.05, l = 0.15, e = 0.02): piston B and rod centre G at crank θ.
fn slider_crank<T: Scalar>(theta: T) -> ([T; 2], [T; 2]) {
    let (r, l, e) = (T::cst(0.05), T::cst(0.15), T::cst(0.02));
    let (ax, ay) = (r * theta.cos(), r * theta.sin());
    let bx = ax + (l * l - (e - ay) * (e - ay)).sqrt();
    ([bx, e], [(ax + bx) / T::cst(2.0), (ay + e) / T::cst(2.0)])
}

#[test]
fn slider_crank_matches_its_closed_form() {
    let k = kinematics("slider-crank.toml", &[]);
    let theta0 = 45f64.to_radians();
    let id = |name: &str| k.model.point_ids.iter().position(|p| p == name).unwrap();
    let (piston, g) = (id("piston"), id("G"));
    let mut q = k.reference();
    for deg in [-60.0, 100.0, 190.0, 280.0] {
        let u: f64 = f64::to_radians(deg);
        let c = k.position(&q, &[u]).unwrap();
        q = c.q;
        let s = k.motion(&q, &[2.0], &[0.5]).unwrap();
        let (b, gc) = slider_crank(Dual2_64::new(theta0 + u, 2.0, 0.5));
        for i in 0..2 {
            close(s.points[piston].position[i], b[i].re, "piston x");
            close(s.points[piston].velocity[i], b[i].v1, "piston v");
            close(s.points[piston].acceleration[i], b[i].v2, "piston a");
            close(s.points[g].position[i], gc[i].re, "G x");
            close(s.points[g].velocity[i], gc[i].v1, "G v");
            close(s.points[g].acceleration[i], gc[i].v2, "G a");
        }
    }
}

/// Lazy tongs of n cells (s = 0.05, φ0 = 30°), O fixed, Q raised by u: the cells stay
/// congruent rectangles of inclination φ with 2 s sin φ = 2 s sin φ0 + u, so the tip is at
/// (−s cos φ0 + 2 n s cos φ, −s sin φ0 + 2 s sin φ).
fn tongs_tip<T: Scalar>(n: usize, u: T) -> [T; 2] {
    let s = T::cst(0.05);
    let phi0 = T::cst(30f64.to_radians());
    let phi = ((T::cst(2.0) * s * phi0.sin() + u) / (T::cst(2.0) * s)).asin();
    [
        -s * phi0.cos() + T::cst(2.0 * n as f64) * s * phi.cos(),
        -s * phi0.sin() + T::cst(2.0) * s * phi.sin(),
    ]
}

#[test]
fn lazy_tongs_tip_matches_its_closed_form() {
    for n in [1usize, 5, 12] {
        let k = kinematics("lazy-tongs.toml", &[&format!("n={n}")]);
        let tip = k
            .model
            .point_ids
            .iter()
            .position(|p| *p == format!("tip#{n}"))
            .unwrap();
        let mut q = k.reference();
        // From 30° down to about 6° and up to about 64°: far outside small-motion territory.
        for u in [-0.04, 0.02, 0.039] {
            let c = k
                .position(&q, &[u])
                .unwrap_or_else(|e| panic!("n={n} u={u}: {e}"));
            q = c.q;
            let s = k.motion(&q, &[0.03], &[-0.01]).unwrap();
            let t = tongs_tip(n, Dual2_64::new(u, 0.03, -0.01));
            for (i, ti) in t.iter().enumerate() {
                close(s.points[tip].position[i], ti.re, "tip x");
                close(s.points[tip].velocity[i], ti.v1, "tip v");
                close(s.points[tip].acceleration[i], ti.v2, "tip a");
            }
        }
    }
}
