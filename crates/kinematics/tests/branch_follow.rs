//! Following a chosen motion branch out of a singular configuration, and through one: the
//! four-bar at its change point and the parallelogram folded flat (graphs/), A02 flat, and a
//! parallelogram driven through its fold from a regular start. Every expected configuration is
//! the closed-form assembly of the four-bar (the intersection of two circles), the branch picked
//! by the sign of the coupler's turn that the graph file's header derives by hand; expected
//! counts come from the headers too, never from screwkit's output.

use screwkit_graph::{Source, load};
use screwkit_kinematics::{BranchError, Kinematics, KinematicsError, Profile};
use screwkit_kinematics::{Trajectory, TrajectorySpec};
use screwkit_test_support::graphs::kinematics_of;
use screwkit_test_support::kinematics;
use std::f64::consts::PI;

/// A planar four-bar: ground pivots O2 = (0, 0) and O4 = (d, 0), crank a, coupler b, rocker c,
/// and the absolute link angles of its reference pose (crank, coupler, rocker from O4 to B).
struct FourBar {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    reference: [f64; 3],
}

impl FourBar {
    /// The two assemblies at crank displacement u: (coupler, rocker) absolute angles, B found
    /// as the intersection of the circles about A (radius b) and O4 (radius c).
    fn assemblies(&self, u: f64) -> [[f64; 2]; 2] {
        let t2 = self.reference[0] + u;
        let (ax, ay) = (self.a * t2.cos(), self.a * t2.sin());
        let (dx, dy) = (self.d - ax, -ay);
        let e = dx.hypot(dy);
        let along = (self.b * self.b - self.c * self.c + e * e) / (2.0 * e);
        let across = (self.b * self.b - along * along).max(0.0).sqrt();
        [1.0, -1.0].map(|side| {
            let bx = ax + (along * dx - side * across * dy) / e;
            let by = ay + (along * dy + side * across * dx) / e;
            [(by - ay).atan2(bx - ax), by.atan2(bx - self.d)]
        })
    }

    /// The joint values (O2, A, B, O4) of an assembly: each joint turns its second body
    /// relative to its first (the headers' joint rates integrated).
    fn joints(&self, u: f64, angles: [f64; 2]) -> [f64; 4] {
        let wrap = |x: f64| (x + PI).rem_euclid(2.0 * PI) - PI;
        let v = wrap(angles[0] - self.reference[1]);
        let w = wrap(angles[1] - self.reference[2]);
        [u, v - u, w - v, w]
    }

    /// The assembly at u on the branch whose coupler turns `ratio` times the crank near u = 0:
    /// of the two, the one whose coupler angle is nearer ratio·u (the branches leave the
    /// crossing at distinct ratios, so for the small u here the choice is unambiguous).
    fn on_branch(&self, u: f64, ratio: f64) -> [f64; 4] {
        let [p, m] = self.assemblies(u).map(|a| self.joints(u, a));
        let coupler = |j: &[f64; 4]| j[0] + j[1];
        if (coupler(&p) - ratio * u).abs() <= (coupler(&m) - ratio * u).abs() {
            p
        } else {
            m
        }
    }
}

/// four-bar-change-point.toml: a = 0.04, b = 0.08, c = 0.06, d = b + c − a; crank at 180°,
/// coupler at 0°, rocker (O4 → B) at 180°. Header: ω3/ω2 = (ab ± √(abcd)) / (b(b + c)).
fn change_point() -> (FourBar, [f64; 2]) {
    let (a, b, c): (f64, f64, f64) = (0.04, 0.08, 0.06);
    let d = b + c - a;
    let root = (a * b * c * d).sqrt();
    let ratios = [
        (a * b + root) / (b * (b + c)),
        (a * b - root) / (b * (b + c)),
    ];
    let fb = FourBar {
        a,
        b,
        c,
        d,
        reference: [PI, 0.0, PI],
    };
    (fb, ratios)
}

/// parallelogram-flat.toml: crank = rocker = a = 0.04, coupler = frame = b = 0.10, every angle
/// 0. Header: ω3 = 0 (parallelogram) or ω3/ω2 = 2a/(a − b) (antiparallelogram).
fn parallelogram() -> (FourBar, [f64; 2]) {
    let (a, b) = (0.04, 0.10);
    let fb = FourBar {
        a,
        b,
        c: a,
        d: b,
        reference: [0.0, 0.0, 0.0],
    };
    (fb, [0.0, 2.0 * a / (a - b)])
}

/// Which header ratio branch K (as screwkit numbers it) has: its tangent's coupler turn over
/// its crank turn, (A + O2)/O2, matched to the nearer of the two.
fn ratio_of(k: &Kinematics, branch: usize, ratios: [f64; 2]) -> f64 {
    let fm = k.finite_mobility(&k.reference()).unwrap();
    let t = &fm.branch_list[branch - 1].tangents[0];
    let (o2, a) = (t.get("O2").unwrap(), t.get("A").unwrap());
    let r = (a + o2) / o2;
    let near = |x: f64| (x - r).abs();
    let want = if near(ratios[0]) < near(ratios[1]) {
        ratios[0]
    } else {
        ratios[1]
    };
    assert!(
        near(want) < 1e-4,
        "branch {branch}: ratio {r} is neither of {ratios:?}"
    );
    want
}

fn assert_joints(q: &[f64], want: [f64; 4], what: &str) {
    for (i, (x, w)) in q.iter().zip(want).enumerate() {
        assert!(
            (x - w).abs() < 1e-9,
            "{what}: joint {i} is {x}, closed form {w}"
        );
    }
}

fn branch_error(e: KinematicsError) -> BranchError {
    match e {
        KinematicsError::Branch(b) => b,
        other => panic!("not a branch error: {other}"),
    }
}

#[test]
fn each_branch_of_a_crossing_is_left_along_by_number() {
    for (file, (fb, ratios)) in [
        ("four-bar-change-point.toml", change_point()),
        ("parallelogram-flat.toml", parallelogram()),
    ] {
        let mut k = kinematics(file, &[]);
        let mut seen = Vec::new();
        // Header: two branches cross.
        for branch in [1, 2] {
            let ratio = ratio_of(&k, branch, ratios);
            seen.push(ratio);
            k.branch = Some(branch);
            for u in [0.3, -0.3, 1.0] {
                let c = k.position(&k.reference(), &[u]).unwrap();
                assert_joints(
                    &c.q,
                    fb.on_branch(u, ratio),
                    &format!("{file} {branch} {u}"),
                );
            }
        }
        assert!(seen[0] != seen[1], "{file}: both numbers name one branch");
    }
}

#[test]
fn the_crank_cannot_tell_the_branches_of_a_crossing_apart() {
    for file in ["four-bar-change-point.toml", "parallelogram-flat.toml"] {
        let k = kinematics(file, &[]);
        // Both header ratios are finite: the crank turns along both branches.
        let e = branch_error(k.position(&k.reference(), &[0.2]).unwrap_err());
        assert_eq!(
            e,
            BranchError::Ambiguous {
                branches: vec![1, 2],
                inputs: "O2".into()
            },
            "{file}"
        );
        assert!(e.is_input_error());
    }
}

#[test]
fn a_branch_number_is_checked() {
    let mut k = kinematics("four-bar-change-point.toml", &[]);
    k.branch = Some(3);
    let e = branch_error(k.position(&k.reference(), &[0.2]).unwrap_err());
    assert_eq!(e, BranchError::OutOfRange { given: 3, count: 2 });
    // The crank-rocker of four-bar.toml is regular at its reference.
    let mut k = kinematics("four-bar.toml", &[]);
    k.branch = Some(1);
    let e = branch_error(k.position(&k.reference(), &[0.2]).unwrap_err());
    assert_eq!(e, BranchError::Regular { given: 1 });
}

/// Simulated from −0.3 to 0.3 in three steps (samples at ±0.3, ±0.174) the motion leaves the
/// singular reference along branch K for the start value, then passes through the crossing
/// between samples 1 and 2 and stays on branch K: every sample is the closed form of K.
#[test]
fn a_motion_driven_through_a_crossing_stays_on_its_branch() {
    for (file, (fb, ratios)) in [
        ("four-bar-change-point.toml", change_point()),
        ("parallelogram-flat.toml", parallelogram()),
    ] {
        let mut k = kinematics(file, &[]);
        for branch in [1, 2] {
            let ratio = ratio_of(&k, branch, ratios);
            k.branch = Some(branch);
            let spec = TrajectorySpec {
                input: "O2".into(),
                from: -0.3,
                to: 0.3,
                duration: 1.0,
                steps: 3,
                profile: Profile::Quintic,
            };
            let samples = Trajectory::new(&k, spec).unwrap().run(|_| {}).unwrap();
            for s in &samples {
                let u = s.state.q[0];
                assert_joints(
                    &s.state.q,
                    fb.on_branch(u, ratio),
                    &format!("{file} branch {branch} t = {}", s.t),
                );
            }
        }
    }
}

/// From rest at the singular reference: the first sample is the reference itself with zero
/// rates, the rest follow the branch.
#[test]
fn a_motion_starts_at_rest_on_its_branch() {
    let (fb, ratios) = parallelogram();
    let mut k = kinematics("parallelogram-flat.toml", &[]);
    let ratio = ratio_of(&k, 2, ratios);
    k.branch = Some(2);
    let spec = TrajectorySpec {
        input: "O2".into(),
        from: 0.0,
        to: 0.5,
        duration: 1.0,
        steps: 4,
        profile: Profile::Cycloidal,
    };
    let samples = Trajectory::new(&k, spec).unwrap().run(|_| {}).unwrap();
    assert!(samples[0].state.q.iter().all(|&x| x == 0.0));
    assert!(samples[0].state.qd.iter().all(|&x| x == 0.0));
    for s in &samples {
        assert_joints(&s.state.q, fb.on_branch(s.state.q[0], ratio), "sample");
    }
}

/// A02 flat (n-four-bar.toml header): crank 0 turns only along branch 0, the parallelogram
/// motion (every crank at the same angle, the couplers level), so driving it needs no choice;
/// crank N turns along all N + 1 branches, so driving it does.
#[test]
fn a02_flat_crank_zero_singles_out_the_parallelogram_motion() {
    let n = 3;
    let mut k = kinematics("n-four-bar.toml", &[&format!("n={n}"), "theta=0"]);
    k.set_inputs(&["O0".to_string()]).unwrap();
    let c = k.position(&k.reference(), &[0.4]).unwrap();
    // Joint values: O_k = phi_k = 0.4, P = psi − phi = −0.4, Q = phi − psi = 0.4.
    for (f, x) in k.model.freedoms.iter().zip(&c.q) {
        let want = if f.label.starts_with('P') { -0.4 } else { 0.4 };
        assert!(
            (x - want).abs() < 1e-9,
            "{}: {x}, closed form {want}",
            f.label
        );
    }
    k.set_inputs(&[format!("O#{n}")]).unwrap();
    let e = branch_error(k.position(&k.reference(), &[0.4]).unwrap_err());
    assert_eq!(
        e,
        BranchError::Ambiguous {
            branches: (1..=n + 1).collect(),
            inputs: format!("O#{n}")
        }
    );
}

/// A02 flat, the branch on which cell 2 folds and cell 1 stays flat (header: rank deficient along
/// it, first-order mobility 2 next to it, real motion 1) cannot be followed; the branch on which
/// cell 1 folds can (rank 3N next to it).
#[test]
fn a02_branches_with_deficient_rank_are_refused() {
    let n = 3;
    let mut k = kinematics("n-four-bar.toml", &[&format!("n={n}"), "theta=0"]);
    k.set_inputs(&[format!("O#{n}")]).unwrap();
    let fm = k.finite_mobility(&k.reference()).unwrap();
    // Branch j of the header: cranks 0 … j−1 still, so the first freedom that moves is
    // P0 (j = 1) or O#j (j ≥ 2).
    let number = |first: &str| {
        1 + (fm.branch_list.iter())
            .position(|b| {
                let t = &b.tangents[0];
                t.components.iter().find(|(_, x)| x.abs() > 1e-4).unwrap().0 == first
            })
            .unwrap()
    };
    k.branch = Some(number("O#2"));
    let e = branch_error(k.position(&k.reference(), &[0.4]).unwrap_err());
    assert_eq!(
        e,
        BranchError::RankDeficient {
            branch: number("O#2"),
            first_order: 2,
            dimension: 1
        }
    );
    k.branch = Some(number("P0"));
    let c = k.position(&k.reference(), &[0.4]).unwrap();
    // Branch 1: crank 0 flat, cell 1 folded (coupler 1 on crank 1: psi_1 = phi_1), cells
    // 2 … N parallelograms: phi_k = 0.4 for k ≥ 1, psi_k = 0 for k ≥ 2.
    for (f, x) in k.model.freedoms.iter().zip(&c.q) {
        let want = match f.label.as_str() {
            "O0" | "Q#1" => 0.0,
            "P0" => 0.4,
            l if l.starts_with('P') => -0.4,
            _ => 0.4,
        };
        assert!(
            (x - want).abs() < 1e-9,
            "{}: {x}, closed form {want}",
            f.label
        );
    }
}

/// A parallelogram (crank = rocker = 0.04, coupler = frame = 0.10) assembled with its crank at
/// 60°, driven by the crank to −90° (u = −150°): it folds flat as the crank passes 0° (u = −60°),
/// where the antiparallelogram motion crosses it, and carries on as a parallelogram (continuity of the tangent, no choice asked):
/// coupler level, rocker parallel to the crank, joints (u, −u, u, u).
#[test]
fn a_parallelogram_driven_through_its_fold_stays_a_parallelogram() {
    let text = r#"
name = "parallelogram at 60 deg"
ground = "frame"
[params]
a = 0.04
b = 0.10
theta = "60 deg"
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
at = ["a*cos(theta)", "a*sin(theta)", 0]
axis = [0, 0, 1]
[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = ["a*cos(theta) + b", "a*sin(theta)", 0]
axis = [0, 0, 1]
[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = ["b", 0, 0]
axis = [0, 0, 1]
[input]
joints = ["O2"]
"#;
    let m = load(&Source::new("parallelogram-60.toml", text.to_string()), &[]).unwrap();
    let k = kinematics_of(&m);
    let spec = TrajectorySpec {
        input: "O2".into(),
        from: 0.0,
        to: -150f64.to_radians(),
        duration: 1.0,
        steps: 7,
        profile: Profile::Quintic,
    };
    let samples = Trajectory::new(&k, spec).unwrap().run(|_| {}).unwrap();
    let past = samples.iter().filter(|s| s.state.q[0] < -PI / 3.0).count();
    assert!(past >= 2, "only {past} samples beyond the fold");
    for s in &samples {
        let u = s.state.q[0];
        assert_joints(&s.state.q, [u, -u, u, u], &format!("t = {}", s.t));
    }
}
