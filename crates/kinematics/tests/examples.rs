//! The example graphs give their literature mobilities. Expected values come from the sources
//! named in each file's header (Bennett 1903, Delassus 1922, Bricard 1927 / Baker 1980, Sarrus'
//! closed form, planar Grübler counts), never from screwkit's output.

use screwkit_graph::Topology;
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility};
use screwkit_test_support::load_graph;

fn mobility_of(file: &str, overrides: &[&str]) -> Mobility {
    let m = load_graph(file, overrides);
    let t = Topology::new(&m);
    Mobility::at_reference(
        &m,
        &t,
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap()
}

/// (file, freedoms, loops, mobility, Grübler–Kutzbach 6(b−1−j)+f)
const EXPECTED: &[(&str, usize, usize, usize, i64)] = &[
    ("four-bar.toml", 4, 1, 1, -2),
    ("slider-crank.toml", 4, 1, 1, -2),
    ("five-bar.toml", 5, 1, 2, -1),
    ("six-bar.toml", 7, 2, 1, -5),
    ("bennett.toml", 4, 1, 1, -2),
    ("bennett-perturbed.toml", 4, 1, 0, -2),
    ("sarrus.toml", 6, 1, 1, 0),
    ("bricard-line-symmetric.toml", 6, 1, 1, 0),
    ("spherical-four-bar.toml", 4, 1, 1, -2),
    ("lazy-tongs.toml", 16, 5, 1, -14),
    // 1 real motion + the coupler's idle spin about the line through the sphere centres.
    ("rssr.toml", 8, 1, 2, 2),
    ("spatial-4r-generic.toml", 4, 1, 0, -2),
];

#[test]
fn example_graphs_have_their_literature_mobility() {
    for &(file, freedoms, loops, mobility, gk) in EXPECTED {
        let m = mobility_of(file, &[]);
        assert_eq!(
            (m.freedoms, m.loops, m.mobility, m.gruebler_kutzbach),
            (freedoms, loops, mobility, gk),
            "{file}: {m:?}"
        );
        assert_eq!(m.rank, freedoms - mobility, "{file}");
        assert_eq!(m.redundant_constraints, 6 * loops - m.rank, "{file}");
        // Every decision has a wide margin: nothing near the tolerance on either side.
        assert!(m.smallest_kept_sigma.unwrap() > 1e-5, "{file}: {m:?}");
        assert!(
            m.largest_dropped_sigma.unwrap_or(0.0) < 1e-13,
            "{file}: {m:?}"
        );
    }
}

#[test]
fn bennett_beats_kutzbach() {
    let m = mobility_of("bennett.toml", &[]);
    assert_eq!((m.mobility, m.gruebler_kutzbach), (1, -2));
    assert_eq!(m.redundant_constraints, 3);
}

#[test]
fn lazy_tongs_have_mobility_one_at_every_length() {
    // Planar Grübler for n cells: 3(2n + 1) − 2(3n + 1) = 1, and the spatial rank is 3 per loop.
    for n in [1usize, 2, 7, 40] {
        let m = mobility_of("lazy-tongs.toml", &[&format!("n={n}")]);
        assert_eq!(m.loops, n, "n={n}");
        assert_eq!(m.mobility, 1, "n={n}: {m:?}");
        assert_eq!(m.redundant_constraints, 3 * n, "n={n}");
    }
}

#[test]
fn mobility_is_invariant_under_the_tolerance_choice() {
    // The gap is so wide that any tolerance between 1e-12 and 1e-6 decides the same rank.
    for &(file, _, _, mobility, _) in EXPECTED {
        for tol in [1e-12, 1e-6] {
            let m = load_graph(file, &[]);
            let t = Topology::new(&m);
            assert_eq!(
                Mobility::at_reference(&m, &t, tol, screwkit_kinematics::Par::Seq)
                    .unwrap()
                    .mobility,
                mobility,
                "{file} at {tol}"
            );
        }
    }
}
