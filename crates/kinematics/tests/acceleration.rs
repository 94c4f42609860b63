//! Velocity and acceleration, checked three independent ways on every example mechanism:
//! (a) Lie brackets (the solver's method), (b) num-dual first and second derivatives of the
//! loop residual (its own rates and accelerations, from the input rates alone) and of the
//! forward kinematics, (c) central finite differences of re-solved positions along a straight
//! line in input space (both inputs moving at once for the five-bar). (a) and (b) must agree to
//! 1e-10; (c) to its truncation and roundoff error, derived from the step below.

use screwkit_kinematics::motion::{dual_motion, dual_point_motion};
use screwkit_test_support::kinematics;

/// (file, input targets) — configurations well away from the reference, on regular branches.
const CASES: &[(&str, &[f64])] = &[
    ("four-bar.toml", &[2.0]),
    ("slider-crank.toml", &[-1.1]),
    ("five-bar.toml", &[0.4, -0.3]),
    ("six-bar.toml", &[0.9]),
    ("bennett.toml", &[1.2]),
    ("sarrus.toml", &[0.5]),
    ("bricard-line-symmetric.toml", &[0.3]),
    ("spherical-four-bar.toml", &[1.0]),
    ("lazy-tongs.toml", &[0.01]),
    ("rssr.toml", &[1.5]),
];

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[test]
fn lie_bracket_and_num_dual_accelerations_agree() {
    let mut points = 0;
    for &(file, targets) in CASES {
        let k = kinematics(file, &[]);
        assert_eq!(k.inputs.len(), targets.len(), "{file}");
        let c = k
            .position(&k.reference(), targets)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        let rates: Vec<f64> = (0..targets.len()).map(|i| 0.7 + 0.3 * i as f64).collect();
        let accels: Vec<f64> = (0..targets.len()).map(|i| -0.4 + 0.9 * i as f64).collect();
        let s = k.motion(&c.q, &rates, &accels).unwrap();
        // (b) solves its own rates: only the configuration and the inputs are shared.
        let dual = dual_motion(
            &k.model,
            &k.geometry,
            &c.q,
            &k.inputs,
            &rates,
            &accels,
            k.options.par,
        )
        .unwrap_or_else(|e| panic!("{file}: {e}"));
        let scale_v = max_abs(&s.qd).max(1.0);
        let scale_a = max_abs(&s.qdd).max(1.0);
        for (f, freedom) in k.model.freedoms.iter().enumerate() {
            let (label, lie, dual) = (
                &freedom.label,
                (s.qd[f], s.qdd[f]),
                (dual.qd[f], dual.qdd[f]),
            );
            assert!(
                (lie.0 - dual.0).abs() <= 1e-10 * scale_v,
                "{file} qd {label}: {} vs {}",
                lie.0,
                dual.0
            );
            assert!(
                (lie.1 - dual.1).abs() <= 1e-10 * scale_a,
                "{file} qdd {label}: {} vs {}",
                lie.1,
                dual.1
            );
        }
        // Points: twists and brackets along (a)'s motion against the second derivative of
        // E_b(q(t)) p along (b)'s.
        let pts = dual_point_motion(&k.model, &k.geometry, &c.q, &dual.qd, &dual.qdd);
        assert_eq!(pts.len(), k.model.point_ids.len(), "{file}: every point");
        points += pts.len();
        for (i, (a, b)) in s.points.iter().zip(&pts).enumerate() {
            let sv = a.velocity.norm().max(1e-3);
            let sa = a.acceleration.norm().max(1e-3);
            assert!((a.position - b.position).norm() < 1e-12, "{file} point {i}");
            assert!(
                (a.velocity - b.velocity).norm() <= 1e-10 * sv,
                "{file} point {i} v"
            );
            assert!(
                (a.acceleration - b.acceleration).norm() <= 1e-10 * sa,
                "{file} point {i} a"
            );
        }
    }
    assert!(points >= 5, "only {points} points compared");
}

/// A unit direction in input space with every component nonzero: (1) for one input,
/// (0.6, −0.8) for two, so a multi-input mechanism is checked with its inputs coupled.
fn direction(inputs: usize) -> Vec<f64> {
    match inputs {
        1 => vec![1.0],
        2 => vec![0.6, -0.8],
        n => panic!("no direction chosen for {n} inputs"),
    }
}

#[test]
fn rates_and_accelerations_match_finite_differences_of_positions() {
    // Along u(t) = u0 + t d (|d| = 1, rates d, zero input acceleration): q̇ = dq/dt and
    // q̈ = d²q/dt². Central differences at h and h/2, Richardson-extrapolated:
    //   first:  R₁ = q̇ − h⁴/480 q⁽⁵⁾, roundoff ≤ 3ε/h;
    //   second: R₂ = q̈ − h⁴/1440 q⁽⁶⁾, roundoff ≤ (16·4 + 4)/3 · ε/h² ≈ 23ε/h²,
    // with ε the error of a re-solved position. The re-solves stop at a residual ≤ 1e-15 and
    // the joint coordinates are O(1), so ε = 1e-14 leaves a factor 10 for the conditioning of
    // the solve; the derivatives q⁽⁵⁾, q⁽⁶⁾ of these linkages are taken below 1e4 (relative to
    // the scale of q̇, q̈). At h = 1e-3 that gives 2e-11 + 3e-11 for q̇ and 7e-15 + 2.3e-7 for
    // q̈: roundoff of the second difference dominates.
    let h: f64 = 1e-3;
    let eps = 1e-14;
    let derivative_bound = 1e4;
    let tol_v = derivative_bound * h.powi(4) / 480.0 + 3.0 * eps / h;
    let tol_a = derivative_bound * h.powi(4) / 1440.0 + 23.0 * eps / (h * h);
    let mut multi_input = 0;
    for &(file, targets) in CASES {
        let k = kinematics(file, &[]);
        // A sliding input moves a length-scale per unit t, a turning one a radian: t is then
        // dimensionless and so are the derivative bounds.
        let d: Vec<f64> = (k.inputs.iter().zip(direction(targets.len())))
            .map(|(&f, di)| {
                let sliding = k.geometry.screws[f].w.norm() == 0.0;
                di * if sliding { k.model.length_scale } else { 1.0 }
            })
            .collect();
        multi_input += usize::from(d.len() > 1);
        let c0 = k.position(&k.reference(), targets).unwrap();
        let at = |t: f64| {
            let u: Vec<f64> = targets.iter().zip(&d).map(|(u0, di)| u0 + t * di).collect();
            let c = k
                .position(&c0.q, &u)
                .unwrap_or_else(|e| panic!("{file} at {t}: {e}"));
            assert!(c.residual <= 1e-15, "{file}: residual {:e}", c.residual);
            c.q
        };
        let (p1, m1, p2, m2) = (at(h), at(-h), at(h / 2.0), at(-h / 2.0));
        let s = k.motion(&c0.q, &d, &vec![0.0; d.len()]).unwrap();
        let scale_v = max_abs(&s.qd).max(1.0);
        let scale_a = max_abs(&s.qdd).max(1.0);
        for f in 0..s.qd.len() {
            let d1 = |p: &[f64], m: &[f64], h: f64| (p[f] - m[f]) / (2.0 * h);
            let d2 = |p: &[f64], m: &[f64], h: f64| (p[f] - 2.0 * c0.q[f] + m[f]) / (h * h);
            let fd_v = (4.0 * d1(&p2, &m2, h / 2.0) - d1(&p1, &m1, h)) / 3.0;
            let fd_a = (4.0 * d2(&p2, &m2, h / 2.0) - d2(&p1, &m1, h)) / 3.0;
            let label = &k.model.freedoms[f].label;
            assert!(
                (s.qd[f] - fd_v).abs() <= tol_v * scale_v,
                "{file} qd {label}: {} vs {fd_v} (tolerance {tol_v:e})",
                s.qd[f]
            );
            assert!(
                (s.qdd[f] - fd_a).abs() <= tol_a * scale_a,
                "{file} qdd {label}: {} vs {fd_a} (tolerance {tol_a:e})",
                s.qdd[f]
            );
        }
    }
    assert_eq!(
        multi_input, 1,
        "the five-bar is checked along a coupled direction"
    );
}

#[test]
fn bennett_keeps_closure_through_a_full_revolution() {
    let k = kinematics("bennett.toml", &[]);
    let mut q = k.reference();
    let mut worst = 0.0f64;
    for step in 1..=72 {
        let target = step as f64 * std::f64::consts::TAU / 72.0;
        let c = k
            .position(&q, &[target])
            .unwrap_or_else(|e| panic!("at {target}: {e}"));
        worst = worst.max(c.residual);
        q = c.q;
    }
    assert!(worst < 1e-12, "worst closure residual {worst:e}");
    // After a full turn of the input the Bennett linkage is back at its reference.
    assert!(
        q.iter().skip(1).all(|x| {
            let r = x.rem_euclid(std::f64::consts::TAU);
            r.min(std::f64::consts::TAU - r) < 1e-9
        }),
        "{q:?}"
    );
}
