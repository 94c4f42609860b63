//! Frames defined by points, against closed forms: the planar four-bar with the coupler frame
//! (origin at the coupler's pin A, X along A→B, Z the plane normal). The closed form is the
//! circle intersection of the open assembly (Norton, "Design of Machinery", ch. 4),
//! differentiated exactly in time with num-dual along θ(t) — no screws, no loop equations
//! (`screwkit_test_support::FourBar`, whose lengths the inline graph below repeats).
//!
//! Truths: a point fixed in the coupler is fixed in the coupler frame (zero relative velocity
//! and acceleration); the rocker's angular velocity relative to the coupler is ψ̇ − γ̇ about
//! the plane normal; the ground pivot O4 seen from the coupler frame moves as Rz(−γ)(O4 − A).

use nalgebra::{ComplexField, Vector3};
use num_dual::Dual2_64;
use screwkit_graph::{Source, load};
use screwkit_kinematics::Kinematics;
use screwkit_kinematics::frames::{
    Direction, FrameError, FrameSpec, PathState, Primary, point_index, relative_motion,
};
use screwkit_test_support::{FourBar, kinematics_of};

/// graphs/four-bar.toml with named points on the coupler at A, B, P and on the ground at O4.
const FOUR_BAR: &str = r#"
name = "four-bar with frame points"
ground = "frame"
[params]
d = 0.10
a = 0.04
b = 0.12
c = 0.09
theta = "60 deg"
Ax = "a*cos(theta)"
Ay = "a*sin(theta)"
e = "sqrt((d - Ax)^2 + Ay^2)"
phi = "atan2(-Ay, d - Ax)"
gamma = "acos((b^2 + e^2 - c^2)/(2*b*e))"
Bx = "Ax + b*cos(phi + gamma)"
By = "Ay + b*sin(phi + gamma)"
p = 0.08
delta = "30 deg"
[[joint]]
id = "O2"
kind = "revolute"
bodies = ["frame", "crank"]
at = [0, 0, 0]
axis = [0, 0, 1]
[[joint]]
id = "A"
kind = "revolute"
bodies = ["crank", "coupler"]
at = ["Ax", "Ay", 0]
axis = [0, 0, 1]
[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = ["Bx", "By", 0]
axis = [0, 0, 1]
[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = ["d", 0, 0]
axis = [0, 0, 1]
[[point]]
id = "Ac"
body = "coupler"
at = ["Ax", "Ay", 0]
[[point]]
id = "Bc"
body = "coupler"
at = ["Bx", "By", 0]
[[point]]
id = "P"
body = "coupler"
at = ["Ax + p*cos(phi + gamma + delta)", "Ay + p*sin(phi + gamma + delta)", 0]
[[point]]
id = "O4"
body = "frame"
at = ["d", 0, 0]
[[point]]
id = "Br"
body = "rocker"
at = ["Bx", "By", 0]
[input]
joints = ["O2"]
"#;

fn kinematics() -> Kinematics {
    kinematics_of(&load(&Source::new("four-bar-frames.toml", FOUR_BAR), &[]).unwrap())
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    let scale = want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol * scale,
        "{what}: got {got:.15e}, want {want:.15e}"
    );
}

fn coupler_frame(k: &Kinematics) -> FrameSpec {
    let p = |n: &str| point_index(&k.model, n).unwrap();
    FrameSpec::from_points(p("Ac"), p("Ac"), p("Bc"), Direction::Ground(Vector3::z()))
}

#[test]
fn coupler_point_is_fixed_and_rocker_rate_is_the_difference_of_angle_rates() {
    let k = kinematics();
    let l = FourBar::GRAPH;
    let frame = coupler_frame(&k);
    let pt = |n: &str| point_index(&k.model, n).unwrap();
    let body = |n: &str| k.model.body_names.iter().position(|b| b == n).unwrap();
    let (rate, accel) = (1.7, -2.3);
    let mut q = k.reference();
    for deg in [-40.0, 30.0, 95.0, 181.0, 250.0] {
        let target = f64::to_radians(deg);
        let c = k.position(&q, &[target]).unwrap();
        q = c.q;
        let s = k.motion(&q, &[rate], &[accel]).unwrap();
        let rel = relative_motion(
            &k.model,
            &k.geometry,
            &frame,
            (&s.q, &s.qd, &s.qdd),
            &[pt("P"), pt("O4"), pt("Br")],
            &[body("rocker"), body("coupler")].map(screwkit_graph::BodyId::new),
        )
        .unwrap();
        // P is fixed in the coupler: constant coordinates (p cos δ, p sin δ, 0).
        let p = &rel.points[0];
        close(p.position.x, l.p * l.delta.cos(), 1e-10, "P x");
        close(p.position.y, l.p * l.delta.sin(), 1e-10, "P y");
        for i in 0..3 {
            close(p.velocity[i], 0.0, 1e-12, "P velocity");
            close(p.acceleration[i], 0.0, 1e-12, "P acceleration");
        }
        // The coupler itself does not turn in its own frame.
        let cb = &rel.bodies[1];
        for i in 0..3 {
            close(cb.angular_velocity[i], 0.0, 1e-12, "coupler ω_rel");
            close(cb.angular_acceleration[i], 0.0, 1e-12, "coupler α_rel");
        }
        // Closed form along θ(t) = θ0 + target + t·rate + t²/2·accel.
        let pose = l.along(FourBar::THETA0 + target, rate, accel);
        let (ca, gamma, psi) = (pose.a, pose.coupler, pose.rocker);
        let wr = &rel.bodies[0];
        close(
            wr.angular_velocity.z,
            psi.v1 - gamma.v1,
            1e-10,
            "ω_rel rocker",
        );
        close(
            wr.angular_acceleration.z,
            psi.v2 - gamma.v2,
            1e-10,
            "α_rel rocker",
        );
        close(wr.angular_velocity.x, 0.0, 1e-12, "ω_rel x");
        close(wr.angular_velocity.y, 0.0, 1e-12, "ω_rel y");
        // O4 (ground) in the coupler frame: Rz(−γ)(O4 − A), differentiated in closed form.
        let dx = Dual2_64::from(l.d) - ca[0];
        let dy = -ca[1];
        let fx = dx * gamma.cos() + dy * gamma.sin();
        let fy = -dx * gamma.sin() + dy * gamma.cos();
        let o4 = &rel.points[1];
        for (got, want, what) in [
            (o4.position.x, fx.re, "O4 x"),
            (o4.position.y, fy.re, "O4 y"),
            (o4.velocity.x, fx.v1, "O4 ẋ"),
            (o4.velocity.y, fy.v1, "O4 ẏ"),
            (o4.acceleration.x, fx.v2, "O4 ẍ"),
            (o4.acceleration.y, fy.v2, "O4 ÿ"),
        ] {
            close(got, want, 1e-10, what);
        }
        // The rocker's copy of B coincides with the coupler's, so it too is fixed at (b, 0, 0).
        let br = &rel.points[2];
        close(br.position.x, l.b, 1e-10, "Br x");
        close(br.velocity.norm(), 0.0, 1e-12, "Br velocity");
        close(br.acceleration.norm(), 0.0, 1e-12, "Br acceleration");
        // The frame's own angular motion is the coupler's, by the independent twist method.
        let cw = &s.bodies[body("coupler")];
        close(rel.frame.angular_velocity.z, cw.twist.w.z, 1e-10, "frame ω");
        close(
            rel.frame.angular_acceleration.z,
            cw.acceleration.w.z,
            1e-10,
            "frame α",
        );
        close(
            rel.frame.angular_velocity.z,
            gamma.v1,
            1e-10,
            "frame ω vs γ̇",
        );
    }
}

#[test]
fn primary_z_keeps_z_exact_and_degenerate_frames_are_errors() {
    let k = kinematics();
    let l = FourBar::GRAPH;
    let pt = |n: &str| point_index(&k.model, n).unwrap();
    let s = k.motion(&k.reference(), &[0.9], &[0.4]).unwrap();
    let path = PathState::new(&k.model, &k.geometry, &s.q, &s.qd, &s.qdd);
    // Z fixed in the ground, X towards the coupler point P from O4: a frame turning with the
    // direction O4→P about z.
    let spec = FrameSpec {
        origin: vec![pt("O4")],
        x: Direction::Toward(vec![pt("P")]),
        z: Direction::Ground(Vector3::new(0.0, 0.0, 2.0)),
        primary: Primary::Z,
    };
    let f = path.frame(&spec).unwrap();
    let abs = f.absolute();
    close(abs.rotation[(2, 2)], 1.0, 1e-15, "Z stays ground z");
    // The closed form at the reference crank angle θ0 with θ̇ = 0.9, θ̈ = 0.4: P = A +
    // p (cos(γ + δ), sin(γ + δ)), r = P − O4. The frame turns with the direction of r, at
    // d/dt atan2(r_y, r_x); P lies on its X axis at |r|, moving along it at d|r|/dt.
    let pose = l.along(FourBar::THETA0, 0.9, 0.4);
    let (ca, gamma) = (pose.a, pose.coupler);
    let rx = ca[0] + (gamma + l.delta).cos() * l.p - l.d;
    let ry = ca[1] + (gamma + l.delta).sin() * l.p;
    let angle = nalgebra::RealField::atan2(ry, rx);
    let length = (rx * rx + ry * ry).sqrt();
    close(abs.angular_velocity.z, angle.v1, 1e-10, "ω of O4→P");
    close(abs.angular_acceleration.z, angle.v2, 1e-10, "α of O4→P");
    let rel = f.point(&path.points[pt("P")]);
    close(rel.position.x, length.re, 1e-12, "P on X");
    close(rel.position.y, 0.0, 1e-12, "P on X");
    close(rel.velocity.x, length.v1, 1e-10, "radial rate");
    close(rel.velocity.y, 0.0, 1e-12, "no transverse rate");
    close(
        rel.acceleration.x - length.v2,
        0.0,
        1e-10,
        "radial acceleration",
    );
    // Errors, not panics.
    let same = FrameSpec::from_points(pt("Ac"), pt("Ac"), pt("Ac"), Direction::Toward(vec![1]));
    assert!(matches!(
        path.frame(&same),
        Err(FrameError::Degenerate { .. })
    ));
    let parallel = FrameSpec::from_points(
        pt("Ac"),
        pt("Ac"),
        pt("Bc"),
        Direction::Toward(vec![pt("Bc")]),
    );
    assert!(matches!(
        path.frame(&parallel),
        Err(FrameError::Degenerate { .. })
    ));
    assert_eq!(
        FrameSpec::by_names(&k.model, "Ac", "Ac", "Zz", "P"),
        Err(FrameError::UnknownPoint("Zz".into()))
    );
    let bad = FrameSpec::from_points(99, 0, 1, Direction::Ground(Vector3::z()));
    assert!(matches!(path.frame(&bad), Err(FrameError::BadIndex { .. })));
}
