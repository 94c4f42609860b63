//! Motion branches and the true local dimension at singular configurations: the IFToMM / A Coruña
//! benchmark A02 (graphs/n-four-bar.toml) flat and vertical, and a mechanism whose motion is
//! really two-dimensional through a change point. Every expected value is derived here or in the
//! graph file's header by hand (the cell closure e^(i phi_(k-1)) + e^(i psi_k) = 1 + e^(i phi_k)),
//! never taken from screwkit's output.

use screwkit_graph::{Source, load};
use screwkit_kinematics::singular::{FiniteMobility, Tangent};
use screwkit_test_support::graphs::kinematics_of;
use screwkit_test_support::kinematics;

/// Tangents are unit vectors: components agree to this (absolute = relative to 1).
const TANGENT_TOLERANCE: f64 = 1e-6;

fn a02(n: usize, theta: &str) -> FiniteMobility {
    let k = kinematics(
        "n-four-bar.toml",
        &[&format!("n={n}"), &format!("theta={theta}")],
    );
    k.finite_mobility(&k.reference()).unwrap()
}

/// The joint rates of A02's branch j (header of n-four-bar.toml): crank rates phi'_k = 0 for
/// k < j and 1 for k ≥ j, coupler rates psi'_k = 1 for k = j ≥ 1 and 0 otherwise; joints
/// O_k = phi'_k, P_(k-1) = psi'_k - phi'_(k-1), Q_k = phi'_k - psi'_k. Normalised, with the
/// labels screwkit gives the joints (O0, P0, then O#k, Q#k, P#k of module copy k).
fn a02_branch(n: usize, j: usize) -> Vec<(String, f64)> {
    let phi = |k: usize| if k >= j { 1.0 } else { 0.0 };
    let psi = |k: usize| if k == j && j >= 1 { 1.0 } else { 0.0 };
    let mut rates = vec![("O0".to_string(), phi(0))];
    for k in 1..=n {
        let p = if k == 1 {
            "P0".to_string()
        } else {
            format!("P#{}", k - 1)
        };
        rates.push((p, psi(k) - phi(k - 1)));
        rates.push((format!("O#{k}"), phi(k)));
        rates.push((format!("Q#{k}"), phi(k) - psi(k)));
    }
    let norm = rates.iter().map(|(_, x)| x * x).sum::<f64>().sqrt();
    rates.into_iter().map(|(l, x)| (l, x / norm)).collect()
}

/// |t · want| for a unit tangent against an expected unit direction given by label.
fn alignment(t: &Tangent, want: &[(String, f64)]) -> f64 {
    want.iter()
        .map(|(l, x)| x * t.get(l).unwrap_or_else(|| panic!("no freedom {l}")))
        .sum::<f64>()
        .abs()
}

#[test]
fn a02_flat_has_n_plus_one_one_dimensional_branches() {
    for n in 1..=6 {
        let r = a02(n, "0");
        // Freedoms 3N + 1, rank 2N flat (two planar equations per loop): first order N + 1.
        assert_eq!(
            (r.first_order, r.rank_here, r.idle_freedoms),
            (n + 1, 2 * n, 0),
            "N = {n}"
        );
        // No two cranks move independently: one-dimensional, N + 1 branches.
        assert_eq!(
            (r.finite, r.branches, r.singular),
            (1, n + 1, true),
            "N = {n}: {r:#?}"
        );
        let mut matched = vec![false; n + 1];
        for b in &r.branch_list {
            assert_eq!(b.dimension, 1, "N = {n}: {b:#?}");
            let t = &b.tangents[0];
            let j = (0..=n)
                .find(|&j| alignment(t, &a02_branch(n, j)) > 1.0 - TANGENT_TOLERANCE)
                .unwrap_or_else(|| panic!("N = {n}: {t:?} is no branch of the header"));
            assert!(!matched[j], "N = {n}: branch {j} found twice");
            matched[j] = true;
            // Along branch j ≥ 1 the first-order mobility is j (cranks 0 … j-2 keep their
            // flutter, plus the branch), 1 along branch 0; rank 3N + 1 - j, 3N.
            let (first, rank) = if j == 0 {
                (1, 3 * n)
            } else {
                (j, 3 * n + 1 - j)
            };
            assert_eq!(
                (b.first_order_nearby, b.rank_nearby, b.rank_deficient),
                (first, rank, j >= 2),
                "N = {n}, branch {j}"
            );
        }
        assert!(matched.iter().all(|&m| m), "N = {n}: {matched:?}");
    }
}

#[test]
fn a02_vertical_is_regular() {
    for n in [1, 2, 4, 6] {
        let r = a02(n, "90deg");
        // Squares: rank 3 per loop, 3N in all, mobility 3N + 1 - 3N = 1.
        assert_eq!(
            (r.first_order, r.finite, r.singular, r.branches, r.rank_here),
            (1, 1, false, 1, 3 * n),
            "N = {n}: {r:#?}"
        );
        let b = &r.branch_list[0];
        assert!(!b.rank_deficient && b.dimension == 1);
        // The parallelogram motion: every crank turns alike, the couplers translate.
        assert!(alignment(&b.tangents[0], &a02_branch(n, 0)) > 1.0 - TANGENT_TOLERANCE);
    }
}

/// Two independent planar four-bars on one frame: four-bar-change-point.toml's (crank a = 0.04,
/// coupler b = 0.08, rocker c = 0.06, frame d = b + c - a, folded flat) and four-bar.toml's
/// crank-rocker at 60° one metre above it. First order 2 + 1 = 3; the motion through here is the
/// change point's two crossing curves times the regular linkage's curve: two 2-dimensional
/// branches, finite mobility 2, rank 2 + 3 here and 3 + 3 next to it.
const TWO_FOUR_BARS: &str = r#"
name = "two independent four-bars, one at its change point"
ground = "frame"

[params]
a = 0.04
b = 0.08
c = 0.06
d = "b + c - a"
ra = 0.04
rb = 0.12
rc = 0.09
rd = 0.10
theta = "60 deg"
Ax = "ra*cos(theta)"
Ay = "1 + ra*sin(theta)"
e = "sqrt((rd - Ax)^2 + (Ay - 1)^2)"
phi = "atan2(1 - Ay, rd - Ax)"
gamma = "acos((rb^2 + e^2 - rc^2)/(2*rb*e))"
Bx = "Ax + rb*cos(phi + gamma)"
By = "Ay + rb*sin(phi + gamma)"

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
at = ["-a", 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = ["b - a", 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = ["d", 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "R2"
kind = "revolute"
bodies = ["frame", "crank2"]
at = [0, 1, 0]
axis = [0, 0, 1]

[[joint]]
id = "RA"
kind = "revolute"
bodies = ["crank2", "coupler2"]
at = ["Ax", "Ay", 0]
axis = [0, 0, 1]

[[joint]]
id = "RB"
kind = "revolute"
bodies = ["coupler2", "rocker2"]
at = ["Bx", "By", 0]
axis = [0, 0, 1]

[[joint]]
id = "R4"
kind = "revolute"
bodies = ["frame", "rocker2"]
at = ["rd", 1, 0]
axis = [0, 0, 1]
"#;

#[test]
fn truly_two_dimensional_motion_through_a_change_point_reads_two() {
    let source = Source::new("two-four-bars.toml", TWO_FOUR_BARS.to_string());
    let m = load(&source, &[]).unwrap();
    let k = kinematics_of(&m);
    let r = k.finite_mobility(&k.reference()).unwrap();
    assert_eq!(
        (r.first_order, r.finite, r.singular, r.branches),
        (3, 2, true, 2),
        "{r:#?}"
    );
    assert_eq!((r.rank_here, r.rank_nearby), (5, Some(6)));
    for b in &r.branch_list {
        assert_eq!((b.dimension, b.rank_deficient), (2, false), "{b:#?}");
        // Each branch moves the regular linkage (R2) and the change-point one (O2) independently:
        // its confirmed tangents span both.
        assert!(b.tangents.len() >= 2, "{b:#?}");
    }
}
