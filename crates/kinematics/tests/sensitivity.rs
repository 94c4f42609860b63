//! Exact design sensitivities against two independent truths:
//!
//! 1. central finite differences of re-solved files: the param is overridden to p ± h
//!    (`ParamOverride`, so the params that depend on it follow, exactly as a user's
//!    `--param`), the file re-loaded, the solve re-run from the (moved) reference to the same
//!    inputs with the same rates and accelerations, and the two states differenced;
//! 2. for the four-bar, the closed-form coupler point (intersection of two circles, Norton,
//!    "Design of Machinery", ch. 4) differentiated with num-dual in time and in a link length —
//!    no screws, no loop equations.
//!
//! Step: h = 1e-5 · |p| (1e-5 absolute for p = 0). The central difference's truncation error is
//! ~h²·f‴/6 ≈ 1e-10 relative, its roundoff ~ ε_solve/h with ε_solve ≈ 1e-15 (the re-solves are
//! closed to 1e-15 conditioned), ≈ 1e-10 relative: a 1e-6 relative tolerance has four orders of
//! margin on both. "Relative" is per quantity, against the largest component of that quantity
//! (every dq/dp, every point's d(position)/dp, …), floored at a logarithmic sensitivity of 1e-3
//! for quantities that vanish (see `check_against_finite_differences`).

use num_dual::{Dual2, Dual64, DualNum};
use screwkit_graph::Mechanism;
use screwkit_kinematics::{Kinematics, KinematicsError, MotionState, Sensitivity};
use screwkit_test_support::{FourBar, kinematics_of, load_graph};

const REL_STEP: f64 = 1e-5;
const TOLERANCE: f64 = 1e-6;

fn load_file(file: &str, overrides: &[&str]) -> (Mechanism, Kinematics) {
    let m = load_graph(file, overrides);
    let mut k = kinematics_of(&m);
    // Close every configuration to roundoff, so that differences of re-solves are clean.
    k.options.tolerance = 1e-15;
    (m, k)
}

/// One drive: inputs to `targets` (displacements from the reference) with `rates`, `accels`.
#[derive(Clone, Copy)]
struct Drive<'a> {
    targets: &'a [f64],
    rates: &'a [f64],
    accels: &'a [f64],
}

fn solve(k: &Kinematics, d: Drive) -> MotionState {
    let c = k.position(&k.reference(), d.targets).unwrap();
    assert!(c.residual < 1e-13, "residual {}", c.residual);
    k.motion(&c.q, d.rates, d.accels).unwrap()
}

/// Every derivative as flat groups, for comparison: q, qd, qdd, position, velocity,
/// acceleration, speed.
const GROUPS: [&str; 7] = [
    "q",
    "qd",
    "qdd",
    "position",
    "velocity",
    "acceleration",
    "speed",
];

fn groups_of(s: &Sensitivity) -> [Vec<f64>; 7] {
    let pts = &s.points;
    let flat = |f: &dyn Fn(&screwkit_kinematics::PointSensitivity) -> [f64; 3]| {
        pts.iter().flat_map(f).collect::<Vec<_>>()
    };
    [
        s.q.clone(),
        s.qd.clone(),
        s.qdd.clone(),
        flat(&|p| p.position.into()),
        flat(&|p| p.velocity.into()),
        flat(&|p| p.acceleration.into()),
        pts.iter().map(|p| p.speed.expect("moving point")).collect(),
    ]
}

fn groups_of_state(s: &MotionState) -> [Vec<f64>; 7] {
    let flat = |f: &dyn Fn(&screwkit_kinematics::PointMotion) -> [f64; 3]| {
        s.points.iter().flat_map(f).collect::<Vec<_>>()
    };
    [
        s.q.clone(),
        s.qd.clone(),
        s.qdd.clone(),
        flat(&|p| p.position.into()),
        flat(&|p| p.velocity.into()),
        flat(&|p| p.acceleration.into()),
        s.points.iter().map(|p| p.velocity.norm()).collect(),
    ]
}

/// Central finite differences of re-solved files.
fn finite_difference(file: &str, param: &str, d: Drive) -> [Vec<f64>; 7] {
    let (m, _) = load_file(file, &[]);
    let p0 = m.param(param).unwrap().value;
    let h = if p0 == 0.0 {
        REL_STEP
    } else {
        REL_STEP * p0.abs()
    };
    let at = |value: f64| {
        let (m, k) = load_file(file, &[format!("{param}={value:.17e}").as_str()]);
        assert_eq!(m.param(param).unwrap().value, value);
        groups_of_state(&solve(&k, d))
    };
    let (plus, minus) = (at(p0 + h), at(p0 - h));
    std::array::from_fn(|g| {
        plus[g]
            .iter()
            .zip(&minus[g])
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect()
    })
}

/// Largest error of each group relative to its largest component, floored per group.
fn relative_errors(got: &[Vec<f64>; 7], truth: &[Vec<f64>; 7], floor: &[f64; 7]) -> [f64; 7] {
    std::array::from_fn(|g| {
        let scale = truth[g].iter().fold(floor[g], |a, x| a.max(x.abs()));
        got[g]
            .iter()
            .zip(&truth[g])
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / scale
    })
}

/// Exact sensitivities against finite differences for every param and drive; returns the
/// worst relative error seen.
fn check_against_finite_differences(file: &str, params: &[&str], drives: &[Drive]) -> f64 {
    let (m, k) = load_file(file, &[]);
    let mut worst = 0.0f64;
    for d in drives {
        let state = solve(&k, *d);
        for &param in params {
            let sens = k.sensitivity(&m, &state, param).unwrap();
            assert!(sens.enters_geometry, "{file}: {param}");
            assert!(sens.residual < 1e-9, "{file}: {param}: {}", sens.residual);
            for &f in &k.inputs {
                assert_eq!((sens.q[f], sens.qd[f], sens.qdd[f]), (0.0, 0.0, 0.0));
            }
            let exact = groups_of(&sens);
            let fd = finite_difference(file, param, *d);
            // Floor: a logarithmic sensitivity (df/f)/(dp/p) of 1e-3, with f the largest
            // value of the quantity in the state — below it a derivative is "zero" (a param
            // that only scales the mechanism leaves every angle unchanged), and the finite
            // differences' roundoff (~1e-10 absolute) must not count as relative error.
            let p0 = m.param(param).unwrap().value.abs();
            let p0 = if p0 == 0.0 { 1.0 } else { p0 };
            let values = groups_of_state(&state);
            let floor: [f64; 7] = std::array::from_fn(|g| {
                1e-3 * values[g].iter().fold(0.0f64, |a, x| a.max(x.abs())) / p0
            });
            let errs = relative_errors(&exact, &fd, &floor);
            let line = GROUPS
                .iter()
                .zip(&errs)
                .map(|(g, e)| format!("{g} {e:.1e}"))
                .collect::<Vec<_>>()
                .join(", ");
            println!("{file} d/d{param} at {:?}: {line}", d.targets);
            for (g, e) in GROUPS.iter().zip(&errs) {
                assert!(
                    *e < TOLERANCE,
                    "{file}: d({g})/d{param} at {:?}: relative error {e:.2e}\nexact {:?}\nfd    {:?}",
                    d.targets,
                    exact,
                    fd
                );
                worst = worst.max(*e);
            }
        }
    }
    worst
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

#[test]
fn four_bar_coupler_point_against_finite_differences() {
    // Crank at 40° and 200° absolute (the reference is at 60°).
    let (t1, t2) = ([deg(40.0 - 60.0)], [deg(200.0 - 60.0)]);
    let drives = [
        Drive {
            targets: &t1,
            rates: &[1.3],
            accels: &[-0.7],
        },
        Drive {
            targets: &t2,
            rates: &[1.3],
            accels: &[-0.7],
        },
    ];
    let worst = check_against_finite_differences(
        "four-bar.toml",
        &["a", "b", "c", "d", "p", "delta"],
        &drives,
    );
    println!("four-bar: worst relative error {worst:.1e}");
}

#[test]
fn slider_crank_against_finite_differences() {
    let (t1, t2) = ([deg(-15.0)], [deg(150.0)]);
    let drives = [
        Drive {
            targets: &t1,
            rates: &[2.0],
            accels: &[0.5],
        },
        Drive {
            targets: &t2,
            rates: &[-1.1],
            accels: &[3.0],
        },
    ];
    let worst =
        check_against_finite_differences("slider-crank.toml", &["r", "l", "e", "theta"], &drives);
    println!("slider-crank: worst relative error {worst:.1e}");
}

#[test]
fn bennett_against_finite_differences() {
    // Changing a, alpha or beta keeps Bennett's condition (b and th2 follow their expressions).
    let t = [deg(25.0)];
    let drives = [Drive {
        targets: &t,
        rates: &[0.8],
        accels: &[0.3],
    }];
    let worst =
        check_against_finite_differences("bennett.toml", &["a", "alpha", "beta", "th1"], &drives);
    println!("Bennett: worst relative error {worst:.1e}");
}

#[test]
fn spherical_four_bar_against_finite_differences() {
    let t = [deg(70.0)];
    let drives = [Drive {
        targets: &t,
        rates: &[1.5],
        accels: &[-2.0],
    }];
    let worst = check_against_finite_differences(
        "spherical-four-bar.toml",
        &["ground_arc", "crank_arc", "pol3", "R"],
        &drives,
    );
    println!("spherical four-bar: worst relative error {worst:.1e}");
}

#[test]
fn lazy_tongs_five_loops_against_finite_differences() {
    // Five loops, chained cell to cell: the loop-local position residual and the world-frame
    // rate closures must agree loop by loop, for loops that do not pass through the ground.
    let t = [0.01];
    let drives = [Drive {
        targets: &t,
        rates: &[0.05],
        accels: &[-0.02],
    }];
    let worst = check_against_finite_differences("lazy-tongs.toml", &["s", "phi"], &drives);
    println!("lazy tongs: worst relative error {worst:.1e}");
}

// ---------------------------------------------------------------------------------------------
// closed form

// The four-bar's coupler point in closed form: `screwkit_test_support::FourBar`, here with the
// file's own link lengths as dual numbers.

type TimeAndParam = Dual2<Dual64>;

#[test]
fn four_bar_coupler_point_against_the_closed_form() {
    // Outer Dual2 in time (v1 velocity, v2 acceleration), inner Dual64 in the link length:
    // the ε part of each gives d(position, velocity, acceleration)/d(length) exactly.
    let (m, k) = load_file("four-bar.toml", &[]);
    let value = |n: &str| m.param(n).unwrap().value;
    let theta0 = value("theta");
    let point = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    let (rate, accel) = (1.3, -0.7);
    let mut worst = 0.0f64;
    for crank in [40.0, 200.0, 300.0] {
        let target = deg(crank) - theta0;
        let state = solve(
            &k,
            Drive {
                targets: &[target],
                rates: &[rate],
                accels: &[accel],
            },
        );
        for param in ["a", "b", "c", "d"] {
            let l = |n: &str| {
                let seed = if n == param { 1.0 } else { 0.0 };
                TimeAndParam::from_re(Dual64::new(value(n), seed))
            };
            let links = FourBar {
                a: l("a"),
                b: l("b"),
                c: l("c"),
                d: l("d"),
                p: l("p"),
                delta: l("delta"),
            };
            let theta = TimeAndParam::new(
                Dual64::from(theta0 + target),
                Dual64::from(rate),
                Dual64::from(accel),
            );
            let truth = links.pose(theta).p;
            let sens = k.sensitivity(&m, &state, param).unwrap();
            let got = &sens.points[point];
            let pairs = [
                (got.position, [truth[0].re.eps, truth[1].re.eps]),
                (got.velocity, [truth[0].v1.eps, truth[1].v1.eps]),
                (got.acceleration, [truth[0].v2.eps, truth[1].v2.eps]),
            ];
            for (what, (exact, closed)) in
                ["position", "velocity", "acceleration"].iter().zip(pairs)
            {
                let scale = closed[0].abs().max(closed[1].abs()).max(1e-9);
                let err = (exact.x - closed[0]).abs().max((exact.y - closed[1]).abs()) / scale;
                assert!(
                    err < 1e-9,
                    "d({what})/d{param} at {crank}°: {exact:?} vs closed form {closed:?} ({err:.1e})"
                );
                assert!(exact.z == 0.0, "planar: d{what}_z/d{param} = {}", exact.z);
                worst = worst.max(err);
            }
            // The speed's derivative from the closed form's velocity.
            let (vx, vy) = (truth[0].v1, truth[1].v1);
            let speed = (vx * vx + vy * vy).sqrt();
            let err = (got.speed.unwrap() - speed.eps).abs() / speed.eps.abs().max(1e-9);
            assert!(err < 1e-9, "d|v|/d{param} at {crank}°: {err:.1e}");
            worst = worst.max(err);
        }
    }
    println!("four-bar against the closed form: worst relative error {worst:.1e}");
}

// ---------------------------------------------------------------------------------------------
// edges

#[test]
fn real_parts_are_the_solved_state_and_rest_gives_zero_rate_derivatives() {
    let (m, k) = load_file("four-bar.toml", &[]);
    let state = solve(
        &k,
        Drive {
            targets: &[1.0],
            rates: &[0.0],
            accels: &[0.0],
        },
    );
    let s = k.sensitivity(&m, &state, "b").unwrap();
    // At rest, v ≡ 0 for every b: the rate and acceleration derivatives vanish and so does
    // the speed's.
    assert!(s.qd.iter().chain(&s.qdd).all(|x| *x == 0.0));
    assert_eq!(s.points[0].speed, Some(0.0));
    assert!(s.q.iter().any(|x| x.abs() > 0.1));
}

#[test]
fn a_param_outside_the_geometry_has_zero_derivatives() {
    // The lazy tongs' `n` is a module count: structure, not geometry.
    let (m, k) = load_file("lazy-tongs.toml", &[]);
    let q = k.reference();
    let state = k.motion(&q, &[0.3], &[0.0]).unwrap();
    let s = k.sensitivity(&m, &state, "n").unwrap();
    assert!(!s.enters_geometry);
    assert!(s.q.iter().chain(&s.qd).chain(&s.qdd).all(|x| *x == 0.0));
    for p in &s.points {
        assert_eq!(
            p.position.norm() + p.velocity.norm() + p.acceleration.norm(),
            0.0
        );
    }
}

#[test]
fn breaking_bennetts_condition_is_refused() {
    // Seeding `b` alone (its expression a·sin β / sin α bypassed) or `th2` alone makes the 4R
    // loop generic, hence rigid: away from the reference there is no derivative to give.
    let (m, k) = load_file("bennett.toml", &[]);
    let state = solve(
        &k,
        Drive {
            targets: &[deg(25.0)],
            rates: &[0.8],
            accels: &[0.0],
        },
    );
    for param in ["b", "th2"] {
        match k.sensitivity(&m, &state, param) {
            Err(KinematicsError::BadInput(why)) => {
                assert!(why.contains("cannot follow"), "{why}");
                assert!(
                    why.contains(&format!("sensitivity to `{param}` does not exist")),
                    "{why}"
                );
            }
            other => panic!("{param}: expected a refusal, got {other:?}"),
        }
    }
    // At the reference every 4R closes whatever b is, so the position derivative exists
    // there (0 for the joints); at rest so do the others. Moving, the generic 4R cannot.
    let moving = k.motion(&k.reference(), &[0.8], &[0.0]).unwrap();
    match k.sensitivity(&m, &moving, "b") {
        Err(KinematicsError::BadInput(why)) => {
            assert!(why.contains("cannot follow"), "{why}");
            assert!(why.contains("sensitivity to `b` does not exist"), "{why}");
        }
        other => panic!("moving at the reference: expected a refusal, got {other:?}"),
    }
    let at_ref = k.motion(&k.reference(), &[0.0], &[0.0]).unwrap();
    let s = k.sensitivity(&m, &at_ref, "b").unwrap();
    assert!(s.q.iter().all(|x| x.abs() < 1e-12), "{:?}", s.q);
}

#[test]
fn an_unknown_param_is_named_with_the_params() {
    let (m, k) = load_file("slider-crank.toml", &[]);
    let state = k.motion(&k.reference(), &[1.0], &[0.0]).unwrap();
    let err = k.sensitivity(&m, &state, "nosuch").unwrap_err();
    assert!(err.is_input_error());
    assert!(
        err.to_string()
            .contains("params: r, l, e, theta, Ax, Ay, Bx"),
        "{err}"
    );
}
