//! States of self-stress of the loop-closure equations and the joints that carry them. The
//! expected counts come from the statics of each case, reasoned in its test (a single loop
//! transmits its loop wrench through every joint; a planar loop's redundant constraints are the
//! out-of-plane wrenches; a loop of full rank carries none), never from screwkit's output.

use screwkit_graph::{Mechanism, Source, Topology, load};
use screwkit_kinematics::ConstraintMatrix;
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility, SelfStress};
use screwkit_test_support::{load_graph, read_graph};

fn analyse(m: &Mechanism) -> (Mobility, SelfStress) {
    let topology = Topology::new(m);
    let c = ConstraintMatrix::reference(m, &topology).unwrap();
    let mobility = Mobility::from_matrix(
        m,
        &topology,
        &c,
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap();
    let stress = SelfStress::from_matrix(
        m,
        &topology,
        &c,
        mobility.rank,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap();
    (mobility, stress)
}

fn carried(s: &SelfStress, joint: &str) -> usize {
    s.carried.iter().find(|j| j.joint == joint).unwrap().states
}

/// Bennett's loop: four revolutes, rank 3, three redundant constraints. In one loop every joint
/// transmits the loop wrench itself (W_j = ±y), so each joint carries all three states.
#[test]
fn every_joint_of_a_single_overconstrained_loop_carries_every_state() {
    let m = load_graph("bennett.toml", &[]);
    let (mobility, s) = analyse(&m);
    assert_eq!(s.states, 3);
    assert_eq!(s.states, mobility.redundant_constraints);
    for j in &m.joints {
        assert_eq!(carried(&s, &j.id), 3, "{}", j.id);
    }
    for state in &s.basis {
        assert_eq!(state.len(), 4, "{state:?}");
    }
}

/// The Watt six-bar: two planar loops sharing joint B. In-plane each loop has rank 3 (the
/// linkage moves, mobility 1 = 7 − 6), so the six redundant constraints are the out-of-plane
/// wrenches (Fz, Mx, My) of each loop. A joint in one loop transmits that loop's wrench; B
/// transmits the difference of the two: every joint carries a three-dimensional space.
#[test]
fn a_planar_linkage_carries_its_out_of_plane_wrenches_at_every_joint() {
    let m = load_graph("six-bar.toml", &[]);
    let (_, s) = analyse(&m);
    assert_eq!(s.states, 6);
    for j in &m.joints {
        assert_eq!(carried(&s, &j.id), 3, "{}", j.id);
    }
}

/// A planar four-bar and an RSSR on one frame, sharing no joint: two independent loops. The
/// RSSR's loop has full rank 6 (8 freedoms, mobility 2 with its idle spin, redundant 0); the
/// four-bar's has rank 3. So all three states live in the four-bar's loop: its four joints
/// carry three each, the RSSR's none — they could be released without a change of mobility.
///
/// The RSSR of `rssr.toml` with its numbers evaluated (the four-bar's file has its own
/// params), one metre above the four-bar on the same frame, appended to `four-bar.toml`.
const RSSR_ABOVE: &str = r#"
[[joint]]
id = "R1"
kind = "revolute"
bodies = ["frame", "crank2"]
at = [0, 0, 1]
axis = [0, 0, 1]

[[joint]]
id = "SA"
kind = "spherical"
bodies = ["crank2", "coupler2"]
at = [0.034641016151377546, 0.019999999999999997, 1]

[[joint]]
id = "SB"
kind = "spherical"
bodies = ["coupler2", "rocker2"]
at = [0, 0.1526383885339465, 0.9848245903371273]

[[joint]]
id = "R2"
kind = "revolute"
bodies = ["rocker2", "frame"]
at = [0, 0.18, 1.06]
axis = [1, 0, 0]
"#;

#[test]
fn a_loop_of_full_rank_carries_no_self_stress() {
    let text = read_graph("four-bar.toml") + RSSR_ABOVE;
    let m = load(&Source::new("four-bar-and-rssr.toml", text), &[]).unwrap();
    let (mobility, s) = analyse(&m);
    assert_eq!((mobility.rank, mobility.mobility), (9, 3));
    assert_eq!(s.states, 3);
    for j in ["O2", "A", "B", "O4"] {
        assert_eq!(carried(&s, j), 3, "{j}");
    }
    for j in ["R1", "SA", "SB", "R2"] {
        assert_eq!(carried(&s, j), 0, "{j}");
    }
    assert_eq!(s.unloaded().collect::<Vec<_>>(), ["R1", "SA", "SB", "R2"]);
    for state in &s.basis {
        assert_eq!(state, &["O2", "A", "B", "O4"]);
    }
}

/// A mechanism without redundant constraints (the RSSR alone) has no state at all.
#[test]
fn an_rssr_has_no_self_stress() {
    let m = load_graph("rssr.toml", &[]);
    let (mobility, s) = analyse(&m);
    assert_eq!(mobility.redundant_constraints, 0);
    assert_eq!(s.states, 0);
    assert!(s.basis.is_empty());
    assert_eq!(s.unloaded().count(), 4);
}
