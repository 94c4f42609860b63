//! The cyclic rank decision (Fourier blocks of a symmetric ring) against the reference path,
//! the dense SVD of the loop-closure matrix of the fully expanded ring, on every file in
//! `graphs/` with a cyclic module, at several N and at the TSDAM ring's lock; and the ring
//! whose symmetry is broken, which the loader must refuse.
//!
//! The two paths decide different matrices (the blocks eliminate the body twists inside one
//! copy; the loop-closure matrix eliminates them along a tree of the whole ring), so their
//! singular values differ; the rank, mobility and redundant constraints — exact integers —
//! must be equal, and both decisions trusted.

use screwkit_graph::{CyclicLoad, CyclicRing, Mechanism, Source, Topology, load, load_cyclic};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility, Par, RankMethod, cyclic_mobility};
use screwkit_test_support::{graph_files, overrides, read_graph};

fn ring(text: &str, params: &[&str]) -> Box<CyclicRing> {
    let source = Source::new("ring.toml", text);
    match load_cyclic(&source, &overrides(params)).expect("the ring loads") {
        CyclicLoad::Symmetric(r) => r,
        CyclicLoad::NotSymmetric { why, .. } => panic!("{params:?}: not symmetric: {why}"),
    }
}

fn expanded(text: &str, params: &[&str]) -> Mechanism {
    load(&Source::new("ring.toml", text), &overrides(params)).expect("the ring expands")
}

fn dense(m: &Mechanism) -> Mobility {
    let topology = Topology::new(m);
    let c = screwkit_kinematics::ConstraintMatrix::reference(m, &topology).unwrap();
    Mobility::from_matrix(m, &topology, &c, DEFAULT_RANK_TOLERANCE, Par::Seq).unwrap()
}

/// Cyclic and dense agree on every count, and both decisions are trusted.
fn check(file: &str, params: &[&str]) -> Mobility {
    let text = read_graph(file);
    let (cyclic, summary) = cyclic_mobility(&ring(&text, params), DEFAULT_RANK_TOLERANCE).unwrap();
    let general = dense(&expanded(&text, params));
    let what = format!("{file} {params:?}");
    assert_eq!(cyclic.method, RankMethod::CyclicFourier);
    for (name, c, g) in [
        ("bodies", cyclic.bodies, general.bodies),
        ("joints", cyclic.joints, general.joints),
        ("freedoms", cyclic.freedoms, general.freedoms),
        ("loops", cyclic.loops, general.loops),
        ("rank", cyclic.rank, general.rank),
        ("mobility", cyclic.mobility, general.mobility),
        (
            "redundant",
            cyclic.redundant_constraints,
            general.redundant_constraints,
        ),
    ] {
        assert_eq!(c, g, "{what}: {name}, cyclic {c} vs dense {g}");
    }
    assert_eq!(
        cyclic.gruebler_kutzbach, general.gruebler_kutzbach,
        "{what}"
    );
    assert_eq!(summary.nullity, cyclic.mobility + 6, "{what}");
    assert!(
        cyclic.rank_warning().is_none(),
        "{what}: {:?}",
        cyclic.rank_warning()
    );
    assert!(
        general.rank_warning().is_none(),
        "{what}: {:?}",
        general.rank_warning()
    );
    cyclic
}

fn cyclic_files() -> Vec<String> {
    let files: Vec<String> = graph_files()
        .into_iter()
        .filter(|f| {
            let text = read_graph(f);
            matches!(
                load_cyclic(&Source::new(f.as_str(), text), &[]),
                Ok(CyclicLoad::Symmetric(_))
            )
        })
        .collect();
    // The three rings and the latched ring: a file dropping out of the list is a regression.
    for f in [
        "tsdam-ring.toml",
        "tsdam-ring-spherical.toml",
        "tsdam-ring-post.toml",
        "tsdam-ring-latched.toml",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} is not found symmetric");
    }
    files
}

#[test]
fn every_symmetric_ring_matches_the_dense_decision() {
    for file in cyclic_files() {
        for n in [3, 4, 6, 12, 20] {
            check(&file, &[&format!("units={n}")]);
        }
    }
}

#[test]
fn the_rings_mobilities_are_the_closed_forms() {
    for n in [3usize, 4, 6, 12, 20] {
        let p = format!("units={n}");
        assert_eq!(check("tsdam-ring.toml", &[&p]).mobility, 1, "N = {n}");
        assert_eq!(
            check("tsdam-ring-spherical.toml", &[&p]).mobility,
            n - 2,
            "N = {n}"
        );
        assert_eq!(check("tsdam-ring-post.toml", &[&p]).mobility, 0, "N = {n}");
    }
}

#[test]
fn the_ring_at_its_lock_gains_two_freedoms_a_unit() {
    for n in [3usize, 4, 6, 12] {
        let m = check("tsdam-ring.toml", &[&format!("units={n}"), "phi=40deg"]);
        assert_eq!(m.mobility, 2 * n, "N = {n}");
    }
}

/// Joint O of copy 7 moved by 1 mm: `1e-3*(abs(k-6.5) + abs(k-7.5) - 2*abs(k-7))` is 1 at k = 7
/// and 0 at every other whole k.
fn perturbed_ring() -> String {
    let text = read_graph("tsdam-ring.toml");
    let joint_o = "id = \"O\"                      # node (0,0): central scissor pivot L1 x L2 (the input)\nkind = \"revolute\"\nbodies = [\"L1\", \"L2\"]\nat = [\"r\", 0, 0]";
    assert!(text.contains(joint_o), "tsdam-ring.toml's joint O changed");
    text.replace(
        joint_o,
        &joint_o.replace(
            "at = [\"r\", 0, 0]",
            "at = [\"r\", 0, \"1e-3*(abs(k-6.5) + abs(k-7.5) - 2*abs(k-7))\"]",
        ),
    )
}

#[test]
fn a_ring_with_one_unit_perturbed_is_not_symmetric() {
    let text = perturbed_ring();
    let source = Source::new("perturbed.toml", text.as_str());
    match load_cyclic(&source, &overrides(&["units=12"])).unwrap() {
        CyclicLoad::NotSymmetric { ring, why } => {
            assert!(ring);
            assert!(why.contains("joint `O` of copy 7"), "{why}");
        }
        CyclicLoad::Symmetric(_) => panic!("a perturbed ring was taken as symmetric"),
    }
    // Below copy 7 the same file is symmetric (the term vanishes at every copy), and the
    // cyclic decision is the dense one.
    let unperturbed = ring(&text, &["units=6"]);
    let (c, _) = cyclic_mobility(&unperturbed, DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!(c.mobility, dense(&expanded(&text, &["units=6"])).mobility);
}

#[test]
fn placements_that_do_not_close_the_ring_are_not_symmetric() {
    let text = read_graph("tsdam-ring.toml");
    for (from, to, why) in [
        (
            "rotate_angle = \"(k-1)*360deg/N\"",
            "rotate_angle = \"(k-1)*350deg/N\"",
            "does not close",
        ),
        (
            "rotate_angle = \"(k-1)*360deg/N\"",
            "rotate_angle = \"(k-1)^2*360deg/N\"",
            "copy 3",
        ),
        (
            "rotate_at = [0, 0, 0]",
            "rotate_at = [0, 0, 0]\ntranslate = [0, 0, \"k\"]",
            "translated",
        ),
        ("shared = []", "shared = [\"hubT\"]", "shared"),
    ] {
        assert!(text.contains(from));
        let changed = text.replacen(from, to, 1);
        match load_cyclic(
            &Source::new("changed.toml", changed),
            &overrides(&["units=8"]),
        ) {
            Ok(CyclicLoad::NotSymmetric { why: reason, .. }) => {
                assert!(reason.contains(why), "{to}: {reason}")
            }
            other => panic!("{to}: {other:?}"),
        }
    }
}

/// Where the loop-closure matrix's decision is unsure (its smallest kept σ ~ 1/N², below 1e-7
/// at 4000 units), the blocks' stays trusted: their smallest kept σ ~ 1/N (the TSDAM ring:
/// 2.7e-3 at 40 units; at least 100 times the tolerance at 4000, far above the dropped ones).
#[test]
fn a_ring_of_4000_units_is_decided_with_a_trusted_gap() {
    let text = read_graph("tsdam-ring.toml");
    let (m, summary) =
        cyclic_mobility(&ring(&text, &["units=4000"]), DEFAULT_RANK_TOLERANCE).unwrap();
    assert_eq!((m.mobility, m.rank, m.joints), (1, 99_999, 100_000));
    assert_eq!(summary.blocks_computed, 2001);
    assert!(m.rank_warning().is_none(), "{:?}", m.rank_warning());
    let kept = m.smallest_kept_sigma.unwrap();
    assert!(kept > 100.0 * DEFAULT_RANK_TOLERANCE, "{kept:e}");
    assert!(m.gap() > 1e6, "{:e}", m.gap());
}
