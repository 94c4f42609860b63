//! Driven motions against independent truths: each profile against its closed form (written
//! out again here, piece by piece) and against central finite differences of its own s; a
//! four-bar run against the closed-form coupler point (intersection of two circles,
//! differentiated exactly in time with num-dual along the profile's θ(t)); the samples against
//! themselves through the trapezoidal rule (∫q̇ = Δq to O(h²)); and runs that cannot proceed.

use screwkit_kinematics::trajectory::{StepFailure, profile_names, short, trapezoidal};
use screwkit_kinematics::{
    InvalidTrajectory, Kinematics, KinematicsError, Profile, Sample, Trajectory, TrajectorySpec,
};
use screwkit_test_support::{FourBar, kinematics};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------------
// profiles

/// (s, ds/dτ, d²s/dτ²) written from the textbook formulas, independently of the library.
fn closed_form(p: Profile, t: f64) -> (f64, f64, f64) {
    match p {
        Profile::Constant => (t, 1.0, 0.0),
        // ramps of ⅓: a = 9/2, v = 3/2; at a corner (to 1e-12) the phase that begins there
        Profile::Trapezoid => {
            if t < 1.0 / 3.0 - 1e-12 {
                (2.25 * t * t, 4.5 * t, 4.5)
            } else if t < 2.0 / 3.0 - 1e-12 {
                (1.5 * t - 0.25, 1.5, 0.0)
            } else {
                (1.0 - 2.25 * (1.0 - t).powi(2), 4.5 * (1.0 - t), -4.5)
            }
        }
        Profile::Triangular => {
            if t < 0.5 - 1e-12 {
                (2.0 * t * t, 4.0 * t, 4.0)
            } else {
                (1.0 - 2.0 * (1.0 - t).powi(2), 4.0 * (1.0 - t), -4.0)
            }
        }
        Profile::Cycloidal => (
            t - (2.0 * PI * t).sin() / (2.0 * PI),
            1.0 - (2.0 * PI * t).cos(),
            2.0 * PI * (2.0 * PI * t).sin(),
        ),
        Profile::Quintic => (
            10.0 * t.powi(3) - 15.0 * t.powi(4) + 6.0 * t.powi(5),
            30.0 * t.powi(2) - 60.0 * t.powi(3) + 30.0 * t.powi(4),
            60.0 * t - 180.0 * t.powi(2) + 120.0 * t.powi(3),
        ),
    }
}

/// Where a profile's acceleration jumps (finite differences across them are meaningless).
fn corners(p: Profile) -> &'static [f64] {
    match p {
        Profile::Trapezoid => &[1.0 / 3.0, 2.0 / 3.0],
        Profile::Triangular => &[0.5],
        _ => &[],
    }
}

#[test]
fn every_profile_matches_its_closed_form() {
    for p in Profile::ALL {
        for i in 0..=1000 {
            let t = i as f64 / 1000.0;
            let v = p.eval(t);
            let (s, ds, dds) = closed_form(p, t);
            assert!((v.s - s).abs() <= 1e-14, "{p} s({t}) = {} vs {s}", v.s);
            assert!((v.ds - ds).abs() <= 1e-13, "{p} ds({t}) = {} vs {ds}", v.ds);
            assert!(
                (v.dds - dds).abs() <= 1e-12,
                "{p} dds({t}) = {} vs {dds}",
                v.dds
            );
        }
    }
}

#[test]
fn every_profile_agrees_with_finite_differences_of_its_position() {
    // Central differences: first derivative with h = 1e-5 (truncation h²/6·s''' ≲ 1e-8,
    // roundoff ε/h ≈ 1e-11); second with h = 1e-4 (truncation h²/12·s'''' ≲ 1e-6, roundoff
    // 4ε/h² ≈ 1e-7).
    for p in Profile::ALL {
        for i in 1..200 {
            let t = i as f64 / 200.0 + 1e-3;
            if t >= 1.0 - 1e-3 || corners(p).iter().any(|c| (t - c).abs() < 1e-3) {
                continue;
            }
            let s = |x: f64| p.eval(x).s;
            let (h1, h2) = (1e-5, 1e-4);
            let d1 = (s(t + h1) - s(t - h1)) / (2.0 * h1);
            let d2 = (s(t + h2) - 2.0 * s(t) + s(t - h2)) / (h2 * h2);
            let v = p.eval(t);
            assert!(
                (v.ds - d1).abs() <= 1e-7,
                "{p} ds({t}) = {} vs FD {d1}",
                v.ds
            );
            assert!(
                (v.dds - d2).abs() <= 1e-5,
                "{p} dds({t}) = {} vs FD {d2}",
                v.dds
            );
            // and the velocity against finite differences of itself
            let dv = (p.eval(t + h1).ds - p.eval(t - h1).ds) / (2.0 * h1);
            assert!(
                (v.dds - dv).abs() <= 1e-6,
                "{p} dds({t}) = {} vs FD of ds {dv}",
                v.dds
            );
        }
    }
}

#[test]
fn profiles_have_their_boundary_values() {
    for p in Profile::ALL {
        let (a, b) = (p.eval(0.0), p.eval(1.0));
        assert_eq!((a.s, b.s), (0.0, 1.0), "{p}");
        // clamped outside [0, 1]
        assert_eq!(p.eval(-0.5), a, "{p}");
        assert_eq!(p.eval(1.5), b, "{p}");
        match p {
            Profile::Constant => {
                assert_eq!((a.ds, b.ds, a.dds, b.dds), (1.0, 1.0, 0.0, 0.0));
            }
            Profile::Trapezoid => {
                assert_eq!((a.ds, b.ds), (0.0, 0.0));
                assert_eq!((a.dds, b.dds), (4.5, -4.5));
                assert!((p.eval(0.5).ds - 1.5).abs() < 1e-15);
                // samples k/N on a corner get the phase that begins there, however k/N rounds
                assert_eq!(p.eval(20.0 / 60.0).dds, 0.0);
                assert_eq!(p.eval(40.0 / 60.0).dds, -4.5);
                assert_eq!(p.eval(1.0 / 3.0).dds, 0.0);
            }
            Profile::Triangular => {
                assert_eq!((a.ds, b.ds), (0.0, 0.0));
                assert_eq!((a.dds, b.dds), (4.0, -4.0));
                assert!((p.eval(0.5).ds - 2.0).abs() < 1e-15);
                assert_eq!(p.eval(0.5).dds, -4.0);
            }
            Profile::Cycloidal | Profile::Quintic => {
                assert!(a.ds.abs() < 1e-15 && b.ds.abs() < 1e-15, "{p}");
                assert!(
                    a.dds.abs() < 1e-14 && b.dds.abs() < 1e-14,
                    "{p}: {a:?} {b:?}"
                );
            }
        }
        // position and velocity are continuous, also across the corners
        for &c in corners(p) {
            let (l, r) = (p.eval(c - 1e-12), p.eval(c + 1e-12));
            assert!(
                (l.s - r.s).abs() < 1e-11 && (l.ds - r.ds).abs() < 1e-10,
                "{p} at {c}"
            );
        }
        // symmetric about τ = ½: s(1 − τ) = 1 − s(τ)
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            assert!(
                (p.eval(1.0 - t).s - (1.0 - p.eval(t).s)).abs() < 1e-14,
                "{p} at {t}"
            );
        }
    }
}

#[test]
fn time_scaling_divides_by_the_duration() {
    let t_total = 2.5;
    for p in Profile::ALL {
        let v = p.at(1.0, t_total);
        let n = p.eval(0.4);
        assert_eq!(v.s, n.s);
        assert!((v.ds - n.ds / 2.5).abs() < 1e-15);
        assert!((v.dds - n.dds / 6.25).abs() < 1e-15);
    }
}

#[test]
fn a_general_trapezoid_has_its_peak_velocity_and_acceleration() {
    for r in [0.1, 0.25, 0.4, 0.5] {
        let v = 1.0 / (1.0 - r);
        let a = v / r;
        assert!((trapezoidal(0.5, r).ds - v).abs() < 1e-12, "ramp {r}");
        assert!((trapezoidal(0.5 * r, r).dds - a).abs() < 1e-12, "ramp {r}");
        assert_eq!(trapezoidal(1.0, r).s, 1.0);
        assert!((trapezoidal(r, r).s - 0.5 * a * r * r).abs() < 1e-14);
    }
}

#[test]
fn profile_names_parse_and_unknown_names_list_the_choices() {
    for p in Profile::ALL {
        assert_eq!(p.name().parse::<Profile>().unwrap(), p);
        assert_eq!(p.name().to_uppercase().parse::<Profile>().unwrap(), p);
        assert_eq!(p.to_string(), p.name());
    }
    assert_eq!(Profile::default(), Profile::Quintic);
    let e = "sinusoid".parse::<Profile>().unwrap_err().to_string();
    assert!(e.contains("`sinusoid`"), "{e}");
    for p in Profile::ALL {
        assert!(e.contains(p.name()), "{e}");
    }
    assert_eq!(
        profile_names(),
        "constant, trapezoid, triangular, cycloidal, quintic"
    );
}

// ---------------------------------------------------------------------------------------------
// the four-bar against its closed form (`screwkit_test_support::FourBar`, the open assembly)

fn spec(
    input: &str,
    from: f64,
    to: f64,
    duration: f64,
    steps: usize,
    p: Profile,
) -> TrajectorySpec {
    TrajectorySpec {
        input: input.to_string(),
        from,
        to,
        duration,
        steps,
        profile: p,
    }
}

fn assert_finite(samples: &[Sample]) {
    for s in samples {
        let st = &s.state;
        let mut all: Vec<f64> = [st.q.as_slice(), &st.qd, &st.qdd].concat();
        for p in &st.points {
            all.extend(p.position.iter().chain(&p.velocity).chain(&p.acceleration));
        }
        all.extend([s.t, s.residual]);
        all.extend(s.input);
        assert!(all.iter().all(|x| x.is_finite()), "sample {}", s.index);
    }
}

#[test]
fn four_bar_run_matches_the_closed_form_coupler_point() {
    let k = kinematics("four-bar.toml", &[]);
    let (v1, duration, n) = (300f64.to_radians(), 2.0, 60);
    let p = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    let crank = k.freedom("O2").unwrap();
    for profile in Profile::ALL {
        let traj = Trajectory::new(&k, spec("O2", 0.0, v1, duration, n, profile)).unwrap();
        let mut seen = Vec::new();
        let samples = traj.run(|s| seen.push(s.index)).unwrap();
        assert_eq!(samples.len(), n + 1);
        assert_eq!(
            seen,
            (0..=n).collect::<Vec<_>>(),
            "progress once per sample"
        );
        assert_finite(&samples);
        let mut previous = 0.0;
        for (i, s) in samples.iter().enumerate() {
            let t = duration * i as f64 / n as f64;
            assert!((s.t - t).abs() < 1e-15 && s.index == i);
            // θ(t) from the test's own closed form of the profile
            let (u, du, ddu) = closed_form(profile, i as f64 / n as f64);
            let (th, thd, thdd) = (v1 * u, v1 * du / duration, v1 * ddu / (duration * duration));
            assert!(
                (s.state.q[crank] - th).abs() < 1e-12,
                "{profile} q at t = {t}"
            );
            assert!(
                (s.state.qd[crank] - thd).abs() < 1e-12,
                "{profile} qd at t = {t}"
            );
            assert!(
                (s.state.qdd[crank] - thdd).abs() < 1e-11,
                "{profile} qdd at t = {t}"
            );
            assert!(s.residual < 1e-12);
            // Each sample is continued from the previous one, not from the reference: the
            // continuation advances the crank by at most `max_step` per accepted step, so
            // without a rejected predictor (none on this regular path) it takes
            // ⌈|Δθ|/max_step⌉ steps for the crank's increment since the previous sample (at
            // most 4 here: 300°·2/60 = 0.17 rad at the triangular profile's peak rate), where
            // starting from the reference would take ⌈|θ|/max_step⌉, up to 105.
            let increment = if i == 0 { th } else { th - previous };
            let bound = (increment.abs() / k.options.max_step).ceil() as usize;
            assert!(
                s.steps <= bound,
                "{profile}: {} continuation steps to sample {i}, Δθ = {increment}",
                s.steps
            );
            previous = th;
            if i % 7 != 0 && i != n {
                continue;
            }
            let truth = FourBar::GRAPH.along(FourBar::THETA0 + th, thd, thdd).p;
            let got = &s.state.points[p];
            for (c, tc) in truth.iter().enumerate() {
                let tol = |x: f64| 1e-9 * x.abs().max(1e-3);
                let what = format!("{profile}, t = {t}, coordinate {c}");
                assert!(
                    (got.position[c] - tc.re).abs() <= tol(tc.re),
                    "x {what}: {} vs {}",
                    got.position[c],
                    tc.re
                );
                assert!(
                    (got.velocity[c] - tc.v1).abs() <= tol(tc.v1),
                    "v {what}: {} vs {}",
                    got.velocity[c],
                    tc.v1
                );
                assert!(
                    (got.acceleration[c] - tc.v2).abs() <= tol(tc.v2),
                    "a {what}: {} vs {}",
                    got.acceleration[c],
                    tc.v2
                );
            }
        }
    }
}

#[test]
fn a_run_that_starts_away_from_the_reference_drives_there_first() {
    let k = kinematics("four-bar.toml", &[]);
    let p = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    let (v0, v1) = (-100f64.to_radians(), 150f64.to_radians());
    let traj = Trajectory::new(&k, spec("O2", v0, v1, 1.0, 10, Profile::Cycloidal)).unwrap();
    let samples = traj.run(|_| {}).unwrap();
    for s in [&samples[0], &samples[10]] {
        let th = s.input[0];
        let truth = FourBar::GRAPH
            .along(FourBar::THETA0 + th, s.input[1], s.input[2])
            .p;
        assert!((s.state.points[p].position[0] - truth[0].re).abs() < 1e-12);
        assert!((s.state.points[p].position[1] - truth[1].re).abs() < 1e-12);
        assert!(
            s.state.points[p].velocity.norm() < 1e-14,
            "cycloidal starts at rest"
        );
    }
    assert_eq!(samples[0].input[0], v0);
    assert_eq!(samples[10].input[0], v1);
}

/// max over samples and freedoms of |q(t_k) − q(t_0) − trapezoidal ∫ q̇|, and the same for the
/// coupler point's position against its velocity.
fn trapezoid_rule_error(k: &Kinematics, profile: Profile, n: usize) -> (f64, f64) {
    let duration = 2.0;
    let traj = Trajectory::new(
        k,
        spec("O2", 0.0, 300f64.to_radians(), duration, n, profile),
    );
    let samples = traj.unwrap().run(|_| {}).unwrap();
    let h = duration / n as f64;
    let (mut eq, mut ep) = (0.0f64, 0.0f64);
    let mut int_q = vec![0.0; k.model.freedom_count()];
    let mut int_p = nalgebra::Vector3::zeros();
    for w in 1..samples.len() {
        let (a, b) = (&samples[w - 1].state, &samples[w].state);
        for (f, int) in int_q.iter_mut().enumerate() {
            *int += 0.5 * h * (a.qd[f] + b.qd[f]);
            let dq = b.q[f] - samples[0].state.q[f];
            eq = eq.max((dq - *int).abs());
        }
        int_p += 0.5 * h * (a.points[0].velocity + b.points[0].velocity);
        let dp = b.points[0].position - samples[0].state.points[0].position;
        ep = ep.max((dp - int_p).norm());
    }
    (eq, ep)
}

#[test]
fn integrating_the_sampled_rates_reproduces_the_positions_to_second_order() {
    let k = kinematics("four-bar.toml", &[]);
    // Constant input rate: the passive joints' accelerations do not vanish at the ends, so the
    // trapezoidal rule's h²/12·[q̈] error term is really there and halving h quarters it.
    let (q1, p1) = trapezoid_rule_error(&k, Profile::Constant, 100);
    let (q2, p2) = trapezoid_rule_error(&k, Profile::Constant, 200);
    let h = 2.0 / 100.0;
    assert!(
        q1 < 2.0 * h * h && p1 < 0.1 * h * h,
        "errors {q1:e}, {p1:e}"
    );
    let (rq, rp) = (q1 / q2, p1 / p2);
    assert!(
        (3.6..4.4).contains(&rq),
        "joint error ratio {rq} ({q1:e} / {q2:e})"
    );
    assert!(
        (3.6..4.4).contains(&rp),
        "point error ratio {rp} ({p1:e} / {p2:e})"
    );
    // A smooth start and stop (quintic): at least second order, too.
    let (q3, _) = trapezoid_rule_error(&k, Profile::Quintic, 100);
    let (q4, _) = trapezoid_rule_error(&k, Profile::Quintic, 200);
    assert!(q3 < 2.0 * h * h && q3 / q4 > 3.6, "quintic {q3:e} / {q4:e}");
}

// ---------------------------------------------------------------------------------------------
// runs that cannot proceed, and settings that are refused

#[test]
fn an_under_actuated_run_fails_at_the_start_with_the_reason() {
    // The five-bar has mobility 2; driving only O1 leaves the tip free.
    let k = kinematics("five-bar.toml", &[]);
    let traj = Trajectory::new(&k, spec("O1", 0.0, 0.5, 1.0, 10, Profile::Quintic)).unwrap();
    assert_eq!(traj.kinematics().inputs, vec![k.freedom("O1").unwrap()]);
    assert_eq!(k.inputs.len(), 2, "the caller's mechanism keeps its inputs");
    let e = traj
        .run(|_| panic!("no sample can be computed"))
        .unwrap_err();
    assert_eq!((e.t(), e.failure.index, e.samples.len()), (0.0, 0, 0));
    assert!(
        matches!(
            e.kinematics(),
            Some(KinematicsError::Underactuated { free: 1, .. })
        ),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(text.contains("t = 0 s") && text.contains("O1"), "{text}");
}

#[test]
fn driving_a_slider_past_its_stroke_fails_at_the_dead_centre() {
    // Offset slider-crank, r = 0.05, l = 0.15, e = 0.02, crank at 45° in the reference: the
    // slider is at x0 = r cos45° + √(l² − (e − r sin45°)²) and reaches at most √((r + l)² − e²)
    // (crank and rod in line), 14.43 mm further on.
    let (r, l, e): (f64, f64, f64) = (0.05, 0.15, 0.02);
    let a = 45f64.to_radians();
    let x0 = r * a.cos() + (l * l - (e - r * a.sin()).powi(2)).sqrt();
    let stroke = ((r + l).powi(2) - e * e).sqrt() - x0;
    assert!((stroke - 0.014430).abs() < 1e-6);

    let k = kinematics("slider-crank.toml", &[]);
    let (to, duration, n) = (0.05, 1.0, 50);
    let traj = Trajectory::new(&k, spec("S", 0.0, to, duration, n, Profile::Constant)).unwrap();
    let err = traj.run(|_| {}).unwrap_err();
    // constant speed 0.05 m/s: the dead centre is at t = stroke/0.05 = 0.2886 s
    let t_dead = stroke / to * duration;
    let dt = duration / n as f64;
    assert!(
        err.t() > t_dead - 3.0 * dt && err.t() <= t_dead + dt,
        "stopped at t = {} (dead centre at {t_dead})",
        err.t()
    );
    assert!(!err.failure.approach);
    assert_eq!(err.samples.len(), err.failure.index);
    assert_finite(&err.samples);
    assert!(
        matches!(*err.failure.cause, StepFailure::Kinematics(_)),
        "{err:?}"
    );
    let piston = k
        .model
        .point_ids
        .iter()
        .position(|id| id == "piston")
        .unwrap();
    for s in &err.samples {
        let x = s.state.points[piston].position.x;
        assert!(
            (x - (x0 + s.input[0])).abs() < 1e-12,
            "piston follows the input"
        );
        assert!(s.input[0] < stroke);
    }
    let text = err.to_string();
    let t = format!("t = {} s", short(err.t()));
    assert!(text.contains(&t) && text.contains("S = "), "{text}");
}

#[test]
fn a_start_value_outside_the_workspace_fails_before_t_0() {
    let k = kinematics("slider-crank.toml", &[]);
    let traj = Trajectory::new(&k, spec("S", 0.03, 0.0, 1.0, 10, Profile::Quintic)).unwrap();
    let err = traj.run(|_| {}).unwrap_err();
    assert!(err.failure.approach && err.samples.is_empty() && err.t() == 0.0);
    assert!(err.to_string().contains("start value"), "{err}");
}

#[test]
fn a_non_finite_number_is_an_error_not_a_sample() {
    // Spoil the coupler point's geometry: the joints still solve, the point does not.
    let mut k = kinematics("four-bar.toml", &[]);
    let p = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    k.geometry.points[p].x = f64::NAN;
    let traj = Trajectory::new(&k, spec("O2", 0.0, 1.0, 1.0, 5, Profile::Quintic)).unwrap();
    let err = traj.run(|_| {}).unwrap_err();
    assert_eq!((err.t(), err.samples.len()), (0.0, 0));
    match &*err.failure.cause {
        StepFailure::NonFinite { what, value } => {
            assert_eq!(what, "position of point `P`");
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("not finite"), "{err}");
}

#[test]
fn bad_settings_are_refused() {
    let k = kinematics("four-bar.toml", &[]);
    let q = Profile::Quintic;
    let bad = |s: TrajectorySpec| Trajectory::new(&k, s).unwrap_err();
    assert!(matches!(
        bad(spec("O2", 0.0, 1.0, 1.0, 0, q)),
        InvalidTrajectory::NoSteps
    ));
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            bad(spec("O2", 0.0, 1.0, d, 10, q)),
            InvalidTrajectory::Duration(_)
        ));
    }
    assert!(matches!(
        bad(spec("O2", f64::NAN, 1.0, 1.0, 10, q)),
        InvalidTrajectory::Value { which: "start", .. }
    ));
    assert!(matches!(
        bad(spec("O2", 0.0, f64::INFINITY, 1.0, 10, q)),
        InvalidTrajectory::Value { which: "end", .. }
    ));
    let e = bad(spec("Q9", 0.0, 1.0, 1.0, 10, q));
    assert!(matches!(e, InvalidTrajectory::Input(_)), "{e:?}");
    assert!(e.to_string().contains("O2"), "names the freedoms: {e}");
}

#[test]
fn message_numbers_are_short() {
    assert_eq!(short(0.30000000000000004), "0.3");
    assert_eq!(short(0.014000000000000002), "0.014");
    assert_eq!(short(5.235987755982989), "5.235988");
    assert_eq!(short(-2.0), "-2");
    assert_eq!(short(0.0), "0");
    assert_eq!(short(1.5e-9), "1.5e-9");
    assert_eq!(short(123456789.0), "1.234568e8");
}

#[test]
fn the_iterator_yields_the_same_samples_lazily() {
    let k = kinematics("four-bar.toml", &[]);
    let traj = Trajectory::new(&k, spec("O2", 0.0, 1.0, 1.0, 4, Profile::Trapezoid)).unwrap();
    let first: Vec<_> = traj.samples().take(2).map(Result::unwrap).collect();
    let all = traj.run(|_| {}).unwrap();
    assert_eq!(traj.len(), 5);
    assert_eq!(traj.samples().count(), 5);
    for (a, b) in first.iter().zip(&all) {
        assert_eq!(a.state.q, b.state.q);
        assert_eq!(a.state.qdd, b.state.qdd);
    }
}

// ---------------------------------------------------------------------------------------------
// holding the other inputs, and instants between samples

/// The five-bar's tip from its crank angles, elbows-out: the intersection of the circles
/// (A, l2) and (B, l3), written out again from the file's stated dimensions.
fn five_bar_tip(theta1: f64, theta4: f64) -> [f64; 2] {
    let (d, l1, l2, l3, l4) = (0.10, 0.06, 0.12, 0.12, 0.06);
    let (ax, ay) = (l1 * theta1.cos(), l1 * theta1.sin());
    let (bx, by) = (d + l4 * theta4.cos(), l4 * theta4.sin());
    let e = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
    let phi = (by - ay).atan2(bx - ax);
    let gamma = ((l2 * l2 + e * e - l3 * l3) / (2.0 * l2 * e)).acos();
    [ax + l2 * (phi + gamma).cos(), ay + l2 * (phi + gamma).sin()]
}

#[test]
fn driving_one_input_holds_the_others_at_the_reference() {
    // Five-bar, two inputs: drive O1 through 40°, hold O5. The tip follows the closed form of
    // the dyad with the right crank at its reference 60°.
    let k = kinematics("five-bar.toml", &[]);
    let o5 = k.freedom("O5").unwrap();
    let tip = k.model.point_ids.iter().position(|id| id == "tip").unwrap();
    let v1 = 40f64.to_radians();
    let traj = Trajectory::holding_other_inputs(&k, spec("O1", 0.0, v1, 1.0, 20, Profile::Quintic))
        .unwrap();
    assert_eq!(traj.held(), vec!["O5".to_string()]);
    let samples = traj.run(|_| {}).unwrap();
    assert_eq!(samples.len(), 21);
    for s in &samples {
        assert_eq!(
            (s.state.q[o5], s.state.qd[o5], s.state.qdd[o5]),
            (0.0, 0.0, 0.0),
            "O5 is held at sample {}",
            s.index
        );
        let want = five_bar_tip(110f64.to_radians() + s.input[0], 60f64.to_radians());
        let got = s.state.points[tip].position;
        let err = ((got.x - want[0]).powi(2) + (got.y - want[1]).powi(2)).sqrt();
        assert!(
            err < 1e-9 * 0.12,
            "sample {}: tip off by {err:e} m",
            s.index
        );
    }
    // Without holding, the same drive leaves the tip free: the five-bar is under-actuated.
    let free = Trajectory::new(&k, spec("O1", 0.0, v1, 1.0, 20, Profile::Quintic)).unwrap();
    assert!(free.run(|_| {}).is_err());
}

#[test]
fn an_instant_between_samples_continues_like_a_sample() {
    // At τ = k/N the fractional solve is the sample itself; half-way it lies between them.
    let k = kinematics("four-bar.toml", &[]);
    let traj = Trajectory::new(&k, spec("O2", 0.0, 1.0, 2.0, 10, Profile::Cycloidal)).unwrap();
    let samples = traj.run(|_| {}).unwrap();
    let at = traj.solve_at_fraction(0.4, &samples[3].state.q).unwrap();
    let s4 = &samples[4];
    assert!((at.t - s4.t).abs() < 1e-15 && at.index == 4);
    for (a, b) in at.state.q.iter().zip(&s4.state.q) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    let mid = traj.solve_at_fraction(0.45, &samples[4].state.q).unwrap();
    let crank = k.freedom("O2").unwrap();
    assert!(samples[4].state.q[crank] < mid.state.q[crank]);
    assert!(mid.state.q[crank] < samples[5].state.q[crank]);
    assert_eq!(mid.input, traj.input_at_fraction(0.45).1);
}
