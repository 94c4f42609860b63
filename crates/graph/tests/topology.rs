//! The cycle basis: one loop per chord, every loop a closed walk that follows each joint's
//! orientation as signed, over hand-made and random multigraphs.

use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngAlgorithm, RngSeed};
use screwkit_graph::{JointId, Mechanism, Source, Topology, load};

/// The RNG seed of every property here: CI runs are deterministic. `PROPTEST_RNG_SEED=<u64>`
/// explores other cases; a failing case is persisted next to this file
/// (`topology.proptest-regressions`, committed) and replayed first on every run.
const SEED: u64 = 0x5c12_e0a1;

fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::with_cases(cases);
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(SEED);
    }
    // The seed means these cases only with this generator.
    c.rng_algorithm = RngAlgorithm::ChaCha;
    c.failure_persistence = Some(Box::new(FileFailurePersistence::WithSource(
        "proptest-regressions",
    )));
    c.source_file = Some(file!());
    c
}

fn mechanism(edges: &[(usize, usize)]) -> Mechanism {
    let mut text = String::from("name = \"random\"\nground = \"b0\"\n");
    for (i, (a, b)) in edges.iter().enumerate() {
        text.push_str(&format!(
            "[[joint]]\nid = \"J{i}\"\nkind = \"revolute\"\nbodies = [\"b{a}\", \"b{b}\"]\nat = [{i}, 0, 0]\naxis = [0, 0, 1]\n"
        ));
    }
    load(&Source::new("random.toml", text), &[]).expect("valid random graph")
}

/// Walk a loop from its base: each term must leave the current body through the joint, in the
/// direction its sign claims, and the walk must come back to the base.
fn assert_closed_walk(m: &Mechanism, t: &Topology) {
    assert_eq!(t.loops.len(), m.joints.len() + 1 - m.bodies.len());
    let mut chords = std::collections::HashSet::new();
    let all_chords: std::collections::HashSet<JointId> = t.loops.iter().map(|l| l.chord).collect();
    for l in &t.loops {
        // Independence: a loop holds its own chord and otherwise only chords of earlier loops,
        // so the loop-by-chord incidence is triangular with a unit diagonal.
        for term in &l.terms {
            if term.joint != l.chord && all_chords.contains(&term.joint) {
                assert!(
                    chords.contains(&term.joint),
                    "loop of chord {} uses the later chord {}",
                    l.chord,
                    term.joint
                );
            }
        }
        assert!(chords.insert(l.chord), "each chord closes one loop");
        assert!(!t.tree.contains(&l.chord));
        let mut at = l.base;
        let mut used = std::collections::HashSet::new();
        for term in &l.terms {
            assert!(used.insert(term.joint), "a joint appears once per loop");
            let [a, b] = m.joints[term.joint].bodies;
            at = match term.sign {
                1 => {
                    assert_eq!(at, a, "positive term leaves from bodies[0]");
                    b
                }
                -1 => {
                    assert_eq!(at, b, "negative term leaves from bodies[1]");
                    a
                }
                s => panic!("sign {s}"),
            };
        }
        assert_eq!(at, l.base, "the loop closes");
        // The two branches both start at the base and end at the same body.
        let (left, right) = l.branches();
        let end = |terms: &[screwkit_graph::LoopTerm]| {
            terms.iter().fold(l.base, |at, t| {
                let [a, b] = m.joints[t.joint].bodies;
                if t.sign > 0 {
                    assert_eq!(at, a);
                    b
                } else {
                    assert_eq!(at, b);
                    a
                }
            })
        };
        assert_eq!(end(&left), end(&right));
    }
    assert_eq!(t.tree.len(), m.bodies.len() - 1);
}

#[test]
fn parallel_joints_make_a_two_joint_loop() {
    let m = mechanism(&[(0, 1), (0, 1)]);
    let t = Topology::new(&m);
    assert_eq!(t.loops.len(), 1);
    assert_eq!(t.loops[0].terms.len(), 2);
    // J0 in the tree (frame → b1, +1), chord J1 closes b0 → b1 (+1), so J0 is walked back (−1).
    let terms: Vec<(usize, i8)> = (t.loops[0].terms.iter())
        .map(|x| (x.joint.index(), x.sign))
        .collect();
    assert_eq!(terms, vec![(1, 1), (0, -1)]);
    assert_closed_walk(&m, &t);
}

#[test]
fn four_bar_loop_by_hand() {
    // frame=0, crank=1, coupler=2, rocker=3: O2 (0,1), A (1,2), B (2,3), O4 (0,3).
    let m = mechanism(&[(0, 1), (1, 2), (2, 3), (0, 3)]);
    let t = Topology::new(&m);
    // BFS from b0: O2 and O4 are tree joints, then A; B closes the loop.
    assert_eq!(t.loops.len(), 1);
    let terms: Vec<(usize, i8)> = (t.loops[0].terms.iter())
        .map(|x| (x.joint.index(), x.sign))
        .collect();
    assert_eq!(terms, vec![(0, 1), (1, 1), (2, 1), (3, -1)]);
    assert_closed_walk(&m, &t);
}

#[test]
fn reversed_joints_get_negative_signs() {
    let m = mechanism(&[(1, 0), (2, 1), (3, 2), (3, 0)]);
    let t = Topology::new(&m);
    assert_closed_walk(&m, &t);
    assert!(t.loops[0].terms.iter().any(|x| x.sign < 0));
}

proptest! {
    #![proptest_config(config(200))]
    #[test]
    fn random_connected_multigraphs(n in 2usize..12, extra in proptest::collection::vec((0usize..12, 0usize..12, any::<bool>()), 0..20), flips in proptest::collection::vec(any::<bool>(), 11)) {
        // A random spanning tree (each body joined to an earlier one) plus random extra joints,
        // parallel ones included, some orientations flipped.
        let mut edges = Vec::new();
        for b in 1..n {
            let parent = (b * 7 + 3) % b;
            edges.push(if flips[b - 1] { (b, parent) } else { (parent, b) });
        }
        for (a, b, flip) in extra {
            let (a, b) = (a % n, b % n);
            if a != b {
                edges.push(if flip { (b, a) } else { (a, b) });
            }
        }
        let m = mechanism(&edges);
        let t = Topology::new(&m);
        assert_closed_walk(&m, &t);
    }
}

#[test]
fn ladder_loops_are_its_squares() {
    // A ladder of n rungs: rails a_0…a_(n-1) (bodies 0, 2, 4, …) and b_0…b_(n-1) (1, 3, 5, …),
    // ground a_0. Its cycle space has n − 1 dimensions and a basis of the n − 1 squares, each of
    // 4 joints — the shortest possible. A breadth-first tree from a_0 runs down both rails (b
    // via rung 0), so the fundamental loop of rung k runs back to the ground: 2k + 2 joints.
    let n = 60;
    let mut edges = Vec::new();
    for k in 0..n {
        edges.push((2 * k, 2 * k + 1)); // rung k
        if k + 1 < n {
            edges.push((2 * k, 2 * k + 2)); // rail a
            edges.push((2 * k + 1, 2 * k + 3)); // rail b
        }
    }
    let m = mechanism(&edges);
    let t = Topology::new(&m);
    assert_closed_walk(&m, &t);
    assert_eq!(t.loops.len(), n - 1);
    for l in &t.loops {
        assert_eq!(l.terms.len(), 4, "loop of chord J{}", l.chord);
    }
}

#[test]
fn wheel_loops_are_its_triangles() {
    // The wheel graph: a rim of n bodies, each joined to the next, and a spoke from each to the
    // ground hub. Every rim joint closes a triangle (spoke, rim, spoke): n loops of 3 joints,
    // none round the rim.
    let n = 40;
    let mut edges = Vec::new();
    for k in 1..=n {
        edges.push((0, k)); // spoke
    }
    for k in 1..=n {
        edges.push((k, k % n + 1)); // rim
    }
    let m = mechanism(&edges);
    let t = Topology::new(&m);
    assert_closed_walk(&m, &t);
    assert_eq!(t.loops.len(), n);
    assert!(t.loops.iter().all(|l| l.terms.len() == 3));
}
