//! Finite mobility and singular configurations against textbook cases. Expected values come
//! from the closed-form reasoning in each graph file's header (the second-order expansion of
//! the planar loop equation about a flat pose, the polygon inequality, the RSSR's idle spin,
//! the literature mobilities of the example graphs), never from screwkit's output.

use screwkit_kinematics::motion::VelocityProblem;
use screwkit_kinematics::singular::{
    FiniteMobility, Tangent, finite_mobility, second_order_defect,
};
use screwkit_kinematics::{KinematicsError, SingularOptions};
use screwkit_test_support::kinematics;
use std::f64::consts::PI;

/// (first order, finite, singular, idle freedoms, branches)
fn outcome(r: &FiniteMobility) -> (usize, usize, bool, usize, usize) {
    (
        r.first_order,
        r.finite,
        r.singular,
        r.idle_freedoms,
        r.branches,
    )
}

fn analyse(file: &str, overrides: &[&str]) -> FiniteMobility {
    let k = kinematics(file, overrides);
    k.finite_mobility(&k.reference()).unwrap()
}

/// Absolute angular-velocity ratios (ω3/ω2, ω4/ω2) of a planar four-bar direction whose joints
/// O2 (frame→crank), A (crank→coupler), B (coupler→rocker), O4 (frame→rocker) all turn their
/// second body about +z: ω2 = q̇_O2, ω3 = q̇_O2 + q̇_A, ω4 = q̇_O4.
fn ratios(t: &Tangent) -> (f64, f64) {
    let (o2, a, b, o4) = (
        t.get("O2").unwrap(),
        t.get("A").unwrap(),
        t.get("B").unwrap(),
        t.get("O4").unwrap(),
    );
    // The loop's angular closure, independent of the analysis: ω2 + (ω3 − ω2) + (ω4 − ω3) = ω4.
    assert!((o2 + a + b - o4).abs() < 1e-12, "{t:?}");
    ((o2 + a) / o2, o4 / o2)
}

/// Every confirmation step of every branch closed the loops and left the singular point.
fn check_evidence(r: &FiniteMobility, rank_nearby: usize) {
    for b in &r.branch_list {
        assert!(!b.second_order_degenerate);
        assert_eq!(b.rank_nearby, rank_nearby);
        let confirmed: Vec<_> = b.evidence.iter().filter(|p| p.confirmed).collect();
        assert_eq!(confirmed.len(), 2, "both senses of a crossing branch exist");
        for p in confirmed {
            assert_eq!(p.steps.len(), 3);
            assert!(p.chord_alignment.unwrap() > 0.999, "{p:?}");
            for s in &p.steps {
                assert!(s.residual < 1e-12, "{s:?}");
                assert!(s.relative_correction < 1e-2, "{s:?}");
                assert_eq!(s.rank, rank_nearby, "{s:?}");
                assert!(s.smallest_kept_sigma > 1e-5, "{s:?}");
            }
        }
    }
}

fn assert_ratio_pairs(r: &FiniteMobility, expected: &[(f64, f64)]) {
    let mut got: Vec<(f64, f64)> = r
        .branch_list
        .iter()
        .map(|b| {
            assert_eq!((b.dimension, b.tangents.len()), (1, 1));
            ratios(&b.tangents[0])
        })
        .collect();
    got.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut want = expected.to_vec();
    want.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9,
            "got {got:?}, want {want:?}"
        );
    }
}

/// Change-point branches (header of four-bar-change-point.toml):
/// ω3/ω2 = (ab ± √(abcd))/(b(b+c)), ω4/ω2 = (a − b ω3/ω2)/c.
fn change_point_branches(a: f64, b: f64, c: f64) -> Vec<(f64, f64)> {
    let d = b + c - a;
    [1.0, -1.0]
        .iter()
        .map(|s| {
            let r = (a * b + s * (a * b * c * d).sqrt()) / (b * (b + c));
            (r, (a - b * r) / c)
        })
        .collect()
}

#[test]
fn change_point_two_branches_cross() {
    let r = analyse("four-bar-change-point.toml", &[]);
    assert_eq!(outcome(&r), (2, 1, true, 0, 2), "{r:#?}");
    assert_eq!((r.rank_here, r.rank_nearby), (2, Some(3)));
    assert_eq!(r.effective(), 1);
    assert_ratio_pairs(&r, &change_point_branches(0.04, 0.08, 0.06));
    check_evidence(&r, 3);
    // Only the in-plane translation along the pivot line carries a second-order condition; the
    // three out-of-plane left-null directions see planar brackets only.
    assert_eq!((r.second_order.forms, r.second_order.nonzero_forms), (4, 1));
    assert!(r.refuted.is_empty());
}

#[test]
fn change_point_holds_for_other_lengths() {
    let (a, b, c) = (0.03, 0.05, 0.09);
    let r = analyse(
        "four-bar-change-point.toml",
        &["a=0.03", "b=0.05", "c=0.09"],
    );
    assert_eq!((r.first_order, r.finite, r.branches), (2, 1, 2));
    assert_ratio_pairs(&r, &change_point_branches(a, b, c));
    check_evidence(&r, 3);
}

#[test]
fn parallelogram_fold_crosses_the_antiparallelogram() {
    let (a, b) = (0.04, 0.10);
    let r = analyse("parallelogram-flat.toml", &[]);
    assert_eq!(outcome(&r), (2, 1, true, 0, 2), "{r:#?}");
    assert_eq!((r.rank_here, r.rank_nearby), (2, Some(3)));
    let anti = 2.0 * a / (a - b);
    assert_ratio_pairs(&r, &[(0.0, 1.0), (anti, 1.0 + b / a * anti)]);
    check_evidence(&r, 3);
}

#[test]
fn stretched_four_bar_is_locked() {
    let r = analyse("four-bar-dead-centre.toml", &[]);
    assert_eq!(outcome(&r), (2, 0, true, 0, 0), "{r:#?}");
    assert_eq!((r.rank_here, r.rank_nearby), (2, None));
    assert_eq!(
        r.second_order.candidates, 0,
        "a definite form has no real root"
    );
    // Evidence: holding a joint a step away from the lock, the loop cannot be closed.
    assert_eq!(r.refuted.len(), 4);
    for p in &r.refuted {
        assert!(!p.confirmed && p.steps.is_empty(), "{p:?}");
        assert!(
            p.failure.as_deref().unwrap().contains("no assembly"),
            "{p:?}"
        );
    }
}

#[test]
fn rssr_idle_spin_is_a_real_but_idle_motion() {
    let k = kinematics("rssr.toml", &[]);
    let q = k.reference();
    let r = k.finite_mobility(&q).unwrap();
    assert_eq!(outcome(&r), (2, 2, false, 1, 1), "{r:#?}");
    assert_eq!(r.effective(), 1, "one input-output motion");
    assert_eq!((r.rank_here, r.rank_nearby), (6, Some(6)));
    // The idle motion turns only the spherical joints: the crank and the rocker stay still.
    let spin = &r.idle[0];
    assert!(spin.get("R1").unwrap().abs() < 1e-12 && spin.get("R2").unwrap().abs() < 1e-12);
    // The real motion is orthogonal to it and moves the crank.
    let motion = &r.branch_list[0].tangents[0];
    assert!(motion.get("R1").unwrap().abs() > 1e-3);
    let dot: f64 = spin
        .values()
        .iter()
        .zip(motion.values())
        .map(|(x, y)| x * y)
        .sum();
    assert!(dot.abs() < 1e-12);
    // The same count as the velocity solver's, with every freedom passive.
    let vp = VelocityProblem::new(
        &k.model,
        &k.geometry,
        &q,
        &[],
        screwkit_kinematics::Par::Seq,
    )
    .unwrap();
    assert_eq!(vp.info(&k.model).idle, r.idle_freedoms);
}

/// (file, overrides, literature mobility, idle freedoms) of configurations that are regular.
const REGULAR: &[(&str, &[&str], usize, usize)] = &[
    ("four-bar.toml", &[], 1, 0),
    ("slider-crank.toml", &[], 1, 0),
    ("five-bar.toml", &[], 2, 0),
    ("six-bar.toml", &[], 1, 0),
    ("bennett.toml", &[], 1, 0),
    ("bennett-perturbed.toml", &[], 0, 0),
    ("sarrus.toml", &[], 1, 0),
    ("bricard-line-symmetric.toml", &[], 1, 0),
    ("spherical-four-bar.toml", &[], 1, 0),
    ("lazy-tongs.toml", &[], 1, 0),
    ("lazy-tongs.toml", &["n=4"], 1, 0),
    ("rssr.toml", &[], 2, 1),
    ("spatial-4r-generic.toml", &[], 0, 0),
    ("tsdam-unit.toml", &[], 1, 0),
];

#[test]
fn example_graphs_are_regular() {
    for &(file, overrides, mobility, idle) in REGULAR {
        let r = analyse(file, overrides);
        let mobile = usize::from(mobility > idle);
        assert_eq!(
            outcome(&r),
            (mobility, mobility, false, idle, mobile),
            "{file} {overrides:?}: {r:#?}"
        );
        assert!(
            r.second_order.largest_form < 1e-12,
            "{file}: {:?}",
            r.second_order
        );
        if mobile == 1 {
            assert_eq!(r.rank_nearby, Some(r.rank_here), "{file}");
            for p in &r.branch_list[0].evidence {
                assert!(p.confirmed, "{file}: {p:?}");
                assert!(p.steps.iter().all(|s| s.residual < 1e-12), "{file}: {p:?}");
            }
        }
    }
}

#[test]
fn second_order_test_is_exact_at_a_regular_point() {
    // At a regular configuration every first-order motion is real, so its Lie-bracket bias lies
    // in the range of J: J q̈ = −b(q̇) is solvable.
    for (file, deg) in [
        ("four-bar.toml", 0.0),
        ("four-bar.toml", 95.0),
        ("bennett.toml", 0.0),
    ] {
        let k = kinematics(file, &[]);
        let q = if deg == 0.0 {
            k.reference()
        } else {
            k.position(&k.reference(), &[deg * PI / 180.0]).unwrap().q
        };
        let vp = VelocityProblem::new(
            &k.model,
            &k.geometry,
            &q,
            &[],
            screwkit_kinematics::Par::Seq,
        )
        .unwrap();
        for n in vp.factor.null_space() {
            let d =
                second_order_defect(&k.model, &k.geometry, &q, &n, 1e-9, k.options.par).unwrap();
            assert!(d < 1e-12, "{file} at {deg}°: {d:e}");
        }
    }
}

#[test]
fn second_order_test_separates_branches_from_the_rest() {
    let k = kinematics("four-bar-change-point.toml", &[]);
    let q = k.reference();
    let r = k.finite_mobility(&q).unwrap();
    let defect =
        |v: &[f64]| second_order_defect(&k.model, &k.geometry, &q, v, 1e-9, k.options.par).unwrap();
    let t1 = r.branch_list[0].tangents[0].values();
    let t2 = r.branch_list[1].tangents[0].values();
    assert!(defect(&t1) < 1e-12 && defect(&t2) < 1e-12);
    // Between the branches the form is of one sign, beyond them of the other: never zero.
    let mid: Vec<f64> = t1.iter().zip(&t2).map(|(a, b)| a + b).collect();
    let far: Vec<f64> = t1.iter().zip(&t2).map(|(a, b)| a - b).collect();
    assert!(defect(&mid) > 1e-3 && defect(&far) > 1e-3);

    // The locked linkage: the form is definite, so every first-order motion fails.
    let k = kinematics("four-bar-dead-centre.toml", &[]);
    let q = k.reference();
    let vp = VelocityProblem::new(
        &k.model,
        &k.geometry,
        &q,
        &[],
        screwkit_kinematics::Par::Seq,
    )
    .unwrap();
    let null = vp.factor.null_space();
    assert_eq!(null.len(), 2);
    for i in 0..36 {
        let phi = PI * f64::from(i) / 36.0;
        let v: Vec<f64> = (0..4)
            .map(|f| phi.cos() * null[0][f] + phi.sin() * null[1][f])
            .collect();
        let d = second_order_defect(&k.model, &k.geometry, &q, &v, 1e-9, k.options.par).unwrap();
        assert!(d > 1e-3, "direction {i}: {d:e}");
    }
}

#[test]
fn change_point_reached_away_from_the_reference() {
    // The Grashof neutral lengths in four-bar.toml's open assembly at θ = 60°; the change point
    // is at crank angle 180° (θ2 = π, coupler θ3 = 0, rocker θ4 = π), written in closed form as
    // joint displacements from that reference.
    let (a, b, c, d, theta) = (0.04, 0.08, 0.06, 0.10, PI / 3.0);
    let k = kinematics(
        "four-bar.toml",
        &["a=0.04", "b=0.08", "c=0.06", "d=0.10", "theta=60deg"],
    );
    let (ax, ay) = (a * theta.cos(), a * theta.sin());
    let e = ((d - ax).powi(2) + ay.powi(2)).sqrt();
    let theta3 = (-ay).atan2(d - ax) + ((b * b + e * e - c * c) / (2.0 * b * e)).acos();
    let (bx, by) = (ax + b * theta3.cos(), ay + b * theta3.sin());
    let theta4 = by.atan2(bx - d);
    let (d2, d3, d4) = (PI - theta, -theta3, PI - theta4);
    let mut q = vec![0.0; 4];
    for (label, v) in [("O2", d2), ("A", d3 - d2), ("B", d4 - d3), ("O4", d4)] {
        q[k.freedom(label).unwrap()] = v;
    }
    let r = k.finite_mobility(&q).unwrap();
    assert!(r.residual < 1e-12);
    assert_eq!(
        (
            r.first_order,
            r.finite,
            r.singular,
            r.branches,
            r.rank_here,
            r.rank_nearby
        ),
        (2, 1, true, 2, 2, Some(3)),
        "{r:#?}"
    );
    assert_ratio_pairs(&r, &change_point_branches(a, b, c));
    check_evidence(&r, 3);

    // Short of the change point the same linkage is regular.
    let before = k.position(&k.reference(), &[PI / 2.0]).unwrap();
    let r = k.finite_mobility(&before.q).unwrap();
    assert_eq!((r.first_order, r.finite, r.singular), (1, 1, false));
}

#[test]
fn tsdam_unit_locks_with_two_knee_branches() {
    // tsdam-unit.toml's header: at φ = 40° both kneed chords are straight; each knee's
    // transverse flutter δ is first-order free while the scissor angle is locked (rank 19,
    // mobility 2). A straight dyad shortens to second order, A–C = 2a sin φ drops by ∝ δ², and
    // both chords span the same distance 2a sin φ, so δ_top² = δ_bottom² fixes the one φ: two
    // curves δ_top = ±δ_bottom cross — finite mobility 1, 2 branches, rank 20 off the lock.
    let r = analyse("tsdam-unit.toml", &["phi=40deg"]);
    assert_eq!(outcome(&r), (2, 1, true, 0, 2), "{r:#?}");
    assert_eq!((r.rank_here, r.rank_nearby), (19, Some(20)));
    for b in &r.branch_list {
        let t = &b.tangents[0];
        // The scissor angle does not move to first order; both knees flutter equally.
        assert!(t.get("O").unwrap().abs() < 1e-9, "{t:?}");
        let (kb, kh) = (t.get("B").unwrap(), t.get("H").unwrap());
        assert!(
            (kb.abs() - kh.abs()).abs() < 1e-9 && kb.abs() > 0.1,
            "{t:?}"
        );
    }
    let signs: Vec<f64> = r
        .branch_list
        .iter()
        .map(|b| (b.tangents[0].get("B").unwrap() * b.tangents[0].get("H").unwrap()).signum())
        .collect();
    assert!(signs.contains(&1.0) && signs.contains(&-1.0), "{signs:?}");
}

#[test]
fn the_decision_does_not_hang_on_the_tolerances() {
    for file in [
        "four-bar-change-point.toml",
        "four-bar-dead-centre.toml",
        "bennett.toml",
    ] {
        let k = kinematics(file, &[]);
        let q = k.reference();
        let base = k.finite_mobility(&q).unwrap();
        for (rank_tolerance, form_tolerance) in [(1e-12, 1e-10), (1e-6, 1e-6)] {
            let opts = SingularOptions {
                rank_tolerance,
                form_tolerance,
                ..SingularOptions::default()
            };
            let r = finite_mobility(&k.model, &k.geometry, &q, &opts).unwrap();
            assert_eq!(
                (r.first_order, r.finite, r.singular, r.branches),
                (base.first_order, base.finite, base.singular, base.branches),
                "{file} at {rank_tolerance:e}/{form_tolerance:e}"
            );
        }
    }
}

#[test]
fn an_unassembled_configuration_is_refused() {
    let k = kinematics("four-bar.toml", &[]);
    let mut q = k.reference();
    q[0] = 0.3;
    // Turning the crank alone by 0.3 rad opens the loop: its largest residual component is the
    // loop's net rotation about z, the crank's 0.3 rad (the translations are centimetres).
    match k.finite_mobility(&q) {
        Err(KinematicsError::BadInput(why)) => {
            assert!(why.contains("not assembled"), "{why}");
            let residual: f64 = why
                .split("residual ")
                .nth(1)
                .and_then(|r| r.trim_end_matches(')').parse().ok())
                .unwrap_or_else(|| panic!("no residual in `{why}`"));
            assert!((residual - 0.3).abs() < 5e-3, "{why}");
        }
        other => panic!("expected a refusal of the open loop, got {other:?}"),
    }
    match k.finite_mobility(&[0.0]) {
        Err(KinematicsError::BadInput(why)) => {
            assert!(why.contains("has 4 joint values, not 1"), "{why}");
        }
        other => panic!("expected a refusal of the short configuration, got {other:?}"),
    }
}

/// Absolute link rates of five-bar-flat.toml's chain from its joint rates.
fn five_bar_link_rates(t: &Tangent) -> [f64; 4] {
    let g = |l: &str| t.get(l).unwrap();
    let w1 = g("O1");
    let w2 = w1 + g("P1");
    let w3 = w2 + g("P2");
    let w4 = w3 + g("P3");
    assert!((w4 - g("O5")).abs() < 1e-12, "angular closure: {t:?}");
    [w1, w2, w3, w4]
}

#[test]
fn five_bar_fold_is_the_vertex_of_a_two_dimensional_cone() {
    let (l, s) = ([0.05, 0.04, 0.03, 0.04], [1.0, 1.0, -1.0, 1.0]);
    let r = analyse("five-bar-flat.toml", &[]);
    assert_eq!(outcome(&r), (3, 2, true, 0, 1), "{r:#?}");
    assert_eq!((r.rank_here, r.rank_nearby), (2, Some(3)));
    let b = &r.branch_list[0];
    assert_eq!(b.dimension, 2);
    assert!(
        b.tangents.len() >= 2,
        "several generators of the cone: {b:?}"
    );
    for t in &b.tangents {
        // Each generator satisfies the closed-form first- and second-order conditions.
        let w = five_bar_link_rates(t);
        let first: f64 = (0..4).map(|i| s[i] * l[i] * w[i]).sum();
        let second: f64 = (0..4).map(|i| s[i] * l[i] * w[i] * w[i]).sum();
        assert!(
            first.abs() < 1e-12 && second.abs() < 1e-9,
            "{t:?}: {first:e} {second:e}"
        );
    }
    for p in b.evidence.iter().filter(|p| p.confirmed) {
        assert!(
            p.steps.iter().all(|s| s.residual < 1e-12 && s.rank == 3),
            "{p:?}"
        );
    }
}

#[test]
fn stretched_five_bar_is_locked() {
    let r = analyse("five-bar-flat.toml", &["s3=1"]);
    assert_eq!(
        (
            r.first_order,
            r.finite,
            r.singular,
            r.branches,
            r.rank_nearby
        ),
        (3, 0, true, 0, None),
        "{r:#?}"
    );
    assert_eq!(r.second_order.candidates, 0);
    assert_eq!(r.refuted.len(), 6);
    assert!(r.refuted.iter().all(|p| !p.confirmed));
}

/// Bennett's relation tan(θ1/2) tan(θ2/2) = K, K = sin((β + α)/2) / sin((β − α)/2) (the file's
/// header): θ2 = 2 atan(K cot(θ1/2)), and with c = cot(θ1/2)
///   dθ2/dθ1   = −K (1 + c²) / (1 + K² c²),
///   d²θ2/dθ1² = K c (1 + c²)(1 − K²) / (1 + K² c²)².
/// Returns (θ2 − θ2_ref, dθ2/dθ1, d²θ2/dθ1²) at θ1 = θ1_ref + q1, for the file's α = 40°,
/// β = 70°, θ1_ref = 120°.
fn bennett_closed_form(q1: f64) -> (f64, f64, f64) {
    let (alpha, beta, th1_ref) = (40f64.to_radians(), 70f64.to_radians(), 120f64.to_radians());
    let k = ((beta + alpha) / 2.0).sin() / ((beta - alpha) / 2.0).sin();
    let th2 = |th1: f64| 2.0 * (k / (th1 / 2.0).tan()).atan();
    let c = 1.0 / ((th1_ref + q1) / 2.0).tan();
    let d1 = -k * (1.0 + c * c) / (1.0 + k * k * c * c);
    let d2 = k * c * (1.0 + c * c) * (1.0 - k * k) / (1.0 + k * k * c * c).powi(2);
    (th2(th1_ref + q1) - th2(th1_ref), d1, d2)
}

/// J1 = +60° takes the Bennett linkage to its folded pose θ1 = π, θ2 = 0 (the file's "singular
/// caveat"). It is not singular at all: the passive Jacobian keeps rank 3 with σ_min/σ_max ≈
/// 0.11, and the motion θ2(θ1) is odd about θ1 = π, so the passive accelerations vanish there.
/// The acceleration bias Σ[q̇_i S_i, q̇_j S_j] cancels to roundoff (~1e-15 against bracket
/// terms of order 1), which the consistency test used to measure against itself and call
/// "inputs not independent" (relative residual 0.91). At the fold and at a regular pose the
/// velocities and accelerations are Bennett's closed form.
#[test]
fn bennett_fold_solves_velocity_and_acceleration_to_the_closed_form() {
    let k = kinematics("bennett.toml", &[]);
    let (j1, j2, j3, j4) = (
        k.freedom("J1").unwrap(),
        k.freedom("J2").unwrap(),
        k.freedom("J3").unwrap(),
        k.freedom("J4").unwrap(),
    );
    for (deg, rate, accel) in [
        (60.0f64, 1.0, 0.0),
        (60.0, 1.0, 0.5),
        (30.0, 1.0, 0.0),
        (30.0, 2.0, -0.7),
    ] {
        let q1 = deg.to_radians();
        let c = k.position(&k.reference(), &[q1]).unwrap();
        let p = VelocityProblem::new(
            &k.model,
            &k.geometry,
            &c.q,
            &k.inputs,
            screwkit_kinematics::Par::Seq,
        )
        .unwrap();
        assert_eq!(p.factor.rank, 3, "J1 = {deg}°");
        assert!(p.factor.smallest_kept().unwrap() > 0.05, "J1 = {deg}°");
        let s = k
            .motion(&c.q, &[rate], &[accel])
            .unwrap_or_else(|e| panic!("J1 = {deg}°, rate {rate}, accel {accel}: {e}"));
        let (q2, d1, d2) = bennett_closed_form(q1);
        let qd2 = d1 * rate;
        let qdd2 = d2 * rate * rate + d1 * accel;
        let what = format!(
            "J1 = {deg}°, rate {rate}, accel {accel}: {:?} {:?}",
            s.qd, s.qdd
        );
        assert!((s.q[j2] - q2).abs() < 1e-9, "{what}");
        assert!((s.qd[j2] - qd2).abs() < 1e-9, "{what}");
        assert!((s.qdd[j2] - qdd2).abs() < 1e-9, "{what}");
        // θ3 = −θ1, θ4 = −θ2 along the motion.
        assert!(
            (s.qd[j3] + rate).abs() < 1e-9 && (s.qd[j4] + qd2).abs() < 1e-9,
            "{what}"
        );
        assert!(
            (s.qdd[j3] + accel).abs() < 1e-9 && (s.qdd[j4] + qdd2).abs() < 1e-9,
            "{what}"
        );
        assert_eq!((s.qd[j1], s.qdd[j1]), (rate, accel));
    }
    // At the fold itself the passive accelerations vanish with a zero input acceleration.
    assert!(bennett_closed_form(std::f64::consts::FRAC_PI_3).2.abs() < 1e-12);
}

/// The stretched four-bar (d = a + b + c) driven by two independent inputs: its rates close the
/// loop to first order (the screw matrix has rank 2, the passive B, O4 columns span it), but the
/// second-order part of the loop equation, −(a u² + b v² + c w²) along the line of the pivots
/// (the file's header), cannot be met: the error names a configuration singular to second
/// order, not dependent inputs.
#[test]
fn locked_dead_centre_is_singular_to_second_order() {
    let mut k = kinematics("four-bar-dead-centre.toml", &[]);
    k.set_inputs(&["O2".to_string(), "A".to_string()]).unwrap();
    let q = k.reference();
    let e = k.motion(&q, &[1.0, 0.0], &[0.0, 0.0]).unwrap_err();
    match &e {
        KinematicsError::SecondOrderSingular {
            rank,
            sigma,
            residual,
        } => {
            assert_eq!(*rank, 2, "{e}");
            assert!(*sigma > 1e-3, "{e}");
            assert!(*residual > 1e-3, "{e}");
        }
        other => panic!("expected a second-order singularity, got {other:?}"),
    }
    let text = e.to_string();
    assert!(text.contains("singular to second order"), "{text}");
    assert!(!text.contains("not independent"), "{text}");
    assert!(!e.is_input_error(), "a computation failure (exit status 1)");
    // At rest nothing is asked of the second order.
    let s = k.motion(&q, &[0.0, 0.0], &[0.0, 0.0]).unwrap();
    assert!(s.qdd.iter().all(|x| x.abs() < 1e-12), "{:?}", s.qdd);
}
