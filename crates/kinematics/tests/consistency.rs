//! The consistency decisions of the dense motion solve (when a right-hand side has no
//! solution, which error names it), how a failed position solve is named, and the body twists
//! the idle-freedom count rests on. Expected outcomes come from the geometry of each case (a
//! triangle cannot move, a locked dead centre has no second-order motion at any speed), never
//! from screwkit's output. Each decision is checked on both velocity methods: the Lie-bracket
//! solve and the num-dual one, which takes nothing from it.

use screwkit_kinematics::motion::{VelocityProblem, body_twists, dual_motion};
use screwkit_kinematics::{Failure, Kinematics, KinematicsError, SolverOptions};
use screwkit_kinematics::{continue_to, newton};
use screwkit_test_support::kinematics;

type Rates = Result<(Vec<f64>, Vec<f64>), KinematicsError>;
type Method = fn(&Kinematics, &[f64], &[f64], &[f64]) -> Rates;

/// (name, joint rates and accelerations from input rates and accelerations at q).
const METHODS: [(&str, Method); 2] = [
    ("Lie brackets", |k, q, rates, accels| {
        k.motion(q, rates, accels).map(|s| (s.qd, s.qdd))
    }),
    ("num-dual", |k, q, rates, accels| {
        dual_motion(
            &k.model,
            &k.geometry,
            q,
            &k.inputs,
            rates,
            accels,
            k.options.par,
        )
        .map(|d| (d.qd, d.qdd))
    }),
];

/// The locked dead centre (`four-bar-dead-centre.toml`: its second-order loop equation
/// −(a u² + b v² + c w²) = 0 has no real solution but 0) is singular to second order whatever
/// the speed: rates λ·(1, 0) scale the bias by λ², and the decision is about the geometry, so it
/// must not change over eight decades of λ. A scale of the residual that is not quadratic in the
/// rates (a floor that is linear in them, or fixed) lets slow or fast motions through.
#[test]
fn second_order_singularity_is_found_at_any_speed() {
    let mut k = kinematics("four-bar-dead-centre.toml", &[]);
    k.set_inputs(&["O2".to_string(), "A".to_string()]).unwrap();
    let q = k.reference();
    for (method, motion) in METHODS {
        for lambda in [1e-4, 1e-2, 1.0, 1e2, 1e4] {
            match motion(&k, &q, &[lambda, 0.0], &[0.0, 0.0]) {
                Err(KinematicsError::SecondOrderSingular { residual, .. }) => {
                    assert!(
                        residual > 1e-3,
                        "{method}, λ = {lambda}: residual {residual}"
                    );
                }
                other => panic!(
                    "{method}, λ = {lambda}: expected a second-order singularity, got {other:?}"
                ),
            }
        }
    }
}

/// The relative residual reported at the dead centre is speed-independent to roundoff (the
/// bias and its scale are both quadratic in the rates).
#[test]
fn second_order_residual_does_not_depend_on_the_speed() {
    let mut k = kinematics("four-bar-dead-centre.toml", &[]);
    k.set_inputs(&["O2".to_string(), "A".to_string()]).unwrap();
    let q = k.reference();
    for (method, motion) in METHODS {
        let residual = |lambda: f64| match motion(&k, &q, &[lambda, 0.0], &[0.0, 0.0]) {
            Err(KinematicsError::SecondOrderSingular { residual, .. }) => residual,
            other => {
                panic!("{method}, λ = {lambda}: expected a second-order singularity, got {other:?}")
            }
        };
        let r1 = residual(1.0);
        for lambda in [1e-3, 1e3] {
            let r = residual(lambda);
            assert!(
                (r - r1).abs() <= 1e-9 * r1,
                "{method}, λ = {lambda}: residual {r}, at λ = 1: {r1}"
            );
        }
    }
}

/// Driving both grounded pivots of a crank-rocker (`four-bar.toml`, mobility 1) over-specifies
/// it: with the other two joints passive the rest is a triangle O2–A–B on the fixed rocker,
/// which cannot move. At rest the zero rates are consistent; an input acceleration of the crank
/// alone is not, and the error must blame the inputs, not a singularity.
#[test]
fn dependent_input_accelerations_are_named_as_such() {
    let mut k = kinematics("four-bar.toml", &[]);
    k.set_inputs(&["O2".to_string(), "O4".to_string()]).unwrap();
    let q = k.reference();
    for (method, motion) in METHODS {
        let (qd, qdd) = motion(&k, &q, &[0.0, 0.0], &[0.0, 0.0]).unwrap();
        assert!(qd.iter().chain(&qdd).all(|x| *x == 0.0), "{method}");
        let e = motion(&k, &q, &[0.0, 0.0], &[1.0, 0.0]).unwrap_err();
        match &e {
            KinematicsError::InconsistentInputs { what, residual } => {
                assert_eq!(what, "the input accelerations", "{method}: {e}");
                assert!(*residual > 1e-3, "{method}: {e}");
            }
            other => panic!("{method}: expected inconsistent inputs, got {other:?}"),
        }
        // The same over-specification at the rate level.
        let e = motion(&k, &q, &[1.0, 0.0], &[0.0, 0.0]).unwrap_err();
        match &e {
            KinematicsError::InconsistentInputs { what, .. } => {
                assert_eq!(what, "the input rates", "{method}: {e}")
            }
            other => panic!("{method}: expected inconsistent inputs, got {other:?}"),
        }
    }
}

/// The locked dead centre is an isolated point of its configuration space (the polygon
/// inequality with equality, `four-bar-dead-centre.toml`), and it is locked at its reference,
/// so its rank there equals the reference rank: what makes it singular is that the crank no
/// longer determines the three passive joints (rank 2 of 3). Driving the crank must name that
/// singular configuration, not report that no assembly was found.
#[test]
fn driving_a_linkage_locked_at_its_reference_names_the_singularity() {
    let k = kinematics("four-bar-dead-centre.toml", &[]);
    let q = k.reference();
    match k.position(&q, &[5f64.to_radians()]) {
        Err(KinematicsError::Solve {
            failure: Failure::Singular {
                rank, generic_rank, ..
            },
            ..
        }) => assert_eq!((rank, generic_rank), (2, 3)),
        other => panic!("expected a singular configuration, got {other:?}"),
    }
}

/// `body_twists` (the sum of the joint screws along the tree path, used by the idle-freedom
/// count and the finite-mobility analysis) against the twists `motion` reports, which
/// accumulate velocity and acceleration together in their own pass: planar and spatial cases.
#[test]
fn body_twists_are_the_motion_s_twists() {
    for (file, rate) in [("four-bar.toml", 1.3), ("bennett.toml", -0.7)] {
        let k = kinematics(file, &[]);
        let q = k.reference();
        let s = k.motion(&q, &[rate], &[0.0]).unwrap();
        let vp = VelocityProblem::new(
            &k.model,
            &k.geometry,
            &q,
            &k.inputs,
            screwkit_kinematics::Par::Seq,
        )
        .unwrap();
        let twists = body_twists(&k.model, &vp.screws, &s.qd);
        let scale = s
            .bodies
            .iter()
            .map(|b| b.twist.to_vector().norm())
            .fold(0.0, f64::max);
        assert!(scale > 0.1, "{file}: nothing moves");
        for (b, (mine, theirs)) in twists.iter().zip(&s.bodies).enumerate() {
            let d = (mine.to_vector() - theirs.twist.to_vector()).norm();
            assert!(d <= 1e-12 * scale, "{file}, body {b}: {d:e}");
        }
    }
}

/// Newton's corrector from a poor start: the four-bar's reference (a closed configuration, q = 0)
/// with its passive joints pushed off by up to 0.5 rad. The residual may shrink slowly at first
/// and must then converge quadratically back to the same configuration; the stall test (a
/// residual that fails to halve, from the fifth iteration on) must not fire on the way.
#[test]
fn newton_returns_from_a_poor_start() {
    let k = kinematics("four-bar.toml", &[]);
    let passive: Vec<usize> = (0..4)
        .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
        .collect();
    let mut most = 0;
    for d in [0.05, 0.2, 0.5] {
        let mut q = k.reference();
        for (&f, w) in passive.iter().zip([1.0, -0.7, 0.4]) {
            q[f] += d * w;
        }
        let (q, iterations) = newton(&k.model, &k.geometry, q, &passive, &k.options)
            .unwrap_or_else(|(_, e)| panic!("d = {d}: {e}"));
        eprintln!("four-bar pushed off by {d} rad: {iterations} Newton iterations");
        assert!(q.iter().all(|x| x.abs() < 1e-12), "d = {d}: {q:?}");
        most = most.max(iterations);
    }
    assert!(most >= 6, "the hardest start took only {most} iterations");
}

/// Both dense velocity methods and the dense position solver refuse a matrix above the dense
/// limit (`MAX_DENSE_ENTRIES`) before allocating it: lazy tongs of 600 cells have 600 loops and
/// 1801 freedoms, a 3600 × 1801 matrix of 6.5e6 entries.
#[test]
fn dense_motion_refuses_what_does_not_fit() {
    let k = kinematics("lazy-tongs.toml", &["n=600"]);
    let q = k.reference();
    assert_eq!((k.model.loops.len(), k.model.freedom_count()), (600, 1801));
    let refused = |r: Result<(), KinematicsError>| match r {
        Err(KinematicsError::TooLarge { rows, cols }) => assert_eq!((rows, cols), (3600, 1801)),
        other => panic!("expected the dense limit, got {other:?}"),
    };
    refused(
        dual_motion(
            &k.model,
            &k.geometry,
            &q,
            &k.inputs,
            &[1.0],
            &[0.0],
            k.options.par,
        )
        .map(|_| ()),
    );
    refused(
        VelocityProblem::new(
            &k.model,
            &k.geometry,
            &q,
            &k.inputs,
            screwkit_kinematics::Par::Seq,
        )
        .map(|_| ()),
    );
    let opts = SolverOptions::default();
    refused(continue_to(&k.model, &k.geometry, &q, &k.inputs, &[0.1], &opts).map(|_| ()));
}

/// With every freedom an input nothing is passive: the (empty) passive Jacobian determines its
/// nothing perfectly, ratio 1 and rank 0 — not 0/0.
#[test]
fn nothing_passive_is_perfectly_conditioned() {
    let mut k = kinematics("four-bar.toml", &[]);
    let all: Vec<String> = k.model.freedoms.iter().map(|f| f.label.clone()).collect();
    k.set_inputs(&all).unwrap();
    let c = k.passive_conditioning(&k.reference()).unwrap();
    assert_eq!((c.ratio, c.rank), (1.0, 0));
}
