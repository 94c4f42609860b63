//! The TSDAM unit and ring at the 80° lock (phi = 40°, chords straight), unlatched and latched.
//!
//! Derivation (graphs/tsdam-unit.toml's lengths): each chord is two halves of length
//! L3 = a sin(phid) spanning the lattice distance A–C = 2a sin(phi). With each half turned by κ
//! from the line A–C, 2 L3 cos κ = 2a sin(phi), so sin(phi) = sin(phid) cos κ: at the lock
//! (κ = 0) phi can only decrease, to second order in κ. Both chords of a unit see the same phi,
//! so cos κ_B = cos κ_H: κ_H = ±κ_B, two curves crossing at the lock, along which phi' = 0 and
//! only the chords move (each half turns by κ against the lattice, so the knee turns by 2κ and
//! each corner pin by κ). First order: the lattice's one freedom (phi) is lost, since a straight
//! chord cannot lengthen to first order, and each knee gains a flutter: 1 − 1 + 2 = 2. So the unit
//! at the lock has first-order mobility 2, finite mobility 1, two branches. In the ring every
//! unit has the same phi (the hubs keep the edge heights a cos phi equal), so all 2N chords share
//! |κ|: the branches are the sign patterns of the 2N knees up to an overall sign, 2^(2N − 1) of
//! them, first-order mobility 2N (the header of graphs/tsdam-ring.toml: rank 23N). Latched
//! (tsdam-unit-latched.toml: each chord one rigid bar), the chord fixes A–C and nothing moves.

use screwkit_kinematics::FiniteMobility;
use screwkit_kinematics::singular::Tangent;
use screwkit_test_support::kinematics;

fn at_lock(file: &str, params: &[&str]) -> FiniteMobility {
    let mut p = vec!["phi=40deg"];
    p.extend(params);
    let k = kinematics(file, &p);
    k.finite_mobility(&k.reference()).unwrap()
}

/// The chord joints of unit `suffix` ("" for the unit file, "#k" in the ring).
fn chord(suffix: &str) -> [String; 6] {
    ["A1", "C1", "G1", "I1", "B", "H"].map(|j| format!("{j}{suffix}"))
}

/// Only the chords move, each corner pin by half its knee, both knees alike in size: returns
/// the knee rates (B, H).
fn check_chords_only(t: &Tangent, units: &[String]) -> Vec<(f64, f64)> {
    let moving: Vec<String> = units.iter().flat_map(|u| chord(u)).collect();
    for (label, x) in &t.components {
        if !moving.contains(label) {
            assert!(
                x.abs() < 1e-6,
                "{label} moves ({x}) though only the chords may"
            );
        }
    }
    units
        .iter()
        .map(|u| {
            let [a1, c1, g1, i1, b, h] = chord(u).map(|l| t.get(&l).unwrap());
            assert!(b.abs() > 1e-3, "knee B{u} still");
            assert!((b.abs() - h.abs()).abs() < 1e-6, "knees B{u} {b}, H{u} {h}");
            for pin in [a1, c1, g1, i1] {
                assert!(
                    (2.0 * pin.abs() - b.abs()).abs() < 1e-6,
                    "pin {pin}, knee {b}"
                );
            }
            (b, h)
        })
        .collect()
}

#[test]
fn the_unit_at_the_lock_has_two_branches_of_knee_flutter() {
    let r = at_lock("tsdam-unit.toml", &[]);
    assert_eq!(
        (r.first_order, r.finite, r.branches, r.singular),
        (2, 1, 2, true),
        "{r:#?}"
    );
    let mut relative = Vec::new();
    for b in &r.branch_list {
        assert_eq!((b.dimension, b.rank_deficient), (1, false));
        let knees = check_chords_only(&b.tangents[0], &[String::new()]);
        relative.push((knees[0].0 * knees[0].1).signum());
    }
    // κ_H = +κ_B on one, −κ_B on the other.
    assert_eq!(relative[0], -relative[1], "{relative:?}");
}

#[test]
fn the_latched_unit_at_the_lock_is_rigid() {
    let r = at_lock("tsdam-unit-latched.toml", &[]);
    assert_eq!((r.first_order, r.finite, r.branches), (0, 0, 0), "{r:#?}");
}

#[test]
fn the_ring_at_the_lock_has_every_knee_sign_pattern() {
    let n = 3;
    let r = at_lock("tsdam-ring.toml", &["units=3"]);
    assert_eq!(
        (r.first_order, r.finite, r.singular),
        (2 * n, 1, true),
        "{r:#?}"
    );
    let units: Vec<String> = (1..=n).map(|k| format!("#{k}")).collect();
    let mut patterns = Vec::new();
    for b in &r.branch_list {
        assert_eq!((b.dimension, b.rank_deficient), (1, false));
        let knees = check_chords_only(&b.tangents[0], &units);
        // The pattern relative to the first knee (the overall sign is the branch's sense).
        let s0 = knees[0].0.signum();
        let p: Vec<bool> = knees
            .iter()
            .flat_map(|(b, h)| [b.signum() == s0, h.signum() == s0])
            .collect();
        assert!(!patterns.contains(&p), "pattern {p:?} twice");
        patterns.push(p);
    }
    // Every pattern of 2N signs up to the overall one: 2^(2N - 1).
    assert_eq!(r.branches, 1 << (2 * n - 1));
}
