//! The closed-form lattice against the paper's own numbers and against elementary geometry.
//!
//! Every expected value here comes from the paper's inputs (height 5.09 m, 80°, 50°, 12.54°)
//! and plane trigonometry, written out in the test; nothing from screwkit's engine.

use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngAlgorithm, RngSeed};
use screwkit_deployable::lattice::{
    PAPER_CHORD_DEG, PAPER_HEIGHT, PAPER_SCISSOR_DEG, PAPER_STOWED_SCISSOR_DEG,
};
use screwkit_deployable::{BARS, Node, TsdamDimensions};

/// The RNG seed of every property here: CI runs are deterministic. `PROPTEST_RNG_SEED=<u64>`
/// explores other cases; a failing case is persisted next to this file
/// (`lattice.proptest-regressions`, committed) and replayed first on every run.
const SEED: u64 = 0x5c12_e0d3;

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

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1.0)
}

/// Angle between two directions, in degrees.
fn angle_deg(u: Vector3<f64>, v: Vector3<f64>) -> f64 {
    (u.dot(&v) / (u.norm() * v.norm()))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

fn pos(d: &TsdamDimensions<f64>, n: Node, phi: f64) -> Vector3<f64> {
    d.node_position(n, phi).expect("node exists below the lock")
}

#[test]
fn lengths_follow_eqs_1_to_4() {
    let d = TsdamDimensions::from_paper();
    // eq. 2: sin 50° = 5.09 / L1; eq. 1: tan 40° = L3 / 2.545; eqs. 3-4: halves.
    let l1 = 5.09 / deg(50.0).sin();
    let l3 = 2.545 * deg(40.0).tan();
    let expected = [
        l1,
        l1,
        l3,
        l3,
        l3,
        l3,
        l1 / 2.0,
        l1 / 2.0,
        l1 / 2.0,
        l1 / 2.0,
        l1 / 4.0,
        l1 / 4.0,
        l1 / 4.0,
        l1 / 4.0,
    ];
    for (n, (&got, &want)) in d.links().iter().zip(&expected).enumerate() {
        assert!(close(got, want, 1e-14), "L{}: {got} vs {want}", n + 1);
        assert_eq!(d.link(n + 1), Some(got));
    }
    // Table 1 prints them to 1 cm: every unrounded length rounds to its entry.
    let table1 = [
        6.64, 6.64, 2.14, 2.14, 2.14, 2.14, 3.32, 3.32, 3.32, 3.32, 1.66, 1.66, 1.66, 1.66,
    ];
    for (n, (&got, &t)) in d.links().iter().zip(&table1).enumerate() {
        assert!(
            (got - t).abs() <= 0.005,
            "L{}: {got} does not round to {t}",
            n + 1
        );
    }
    assert_eq!(d.height, PAPER_HEIGHT);
    assert!(close(d.scissor_angle, deg(PAPER_SCISSOR_DEG), 1e-15));
    assert!(close(d.chord_angle, deg(PAPER_CHORD_DEG), 1e-15));
}

#[test]
fn the_lock_is_the_deployed_80_degrees() {
    let d = TsdamDimensions::from_paper();
    // a sin 40° = (5.09 / (2 sin 50°)) sin 40° = 2.545 tan 40° = L3, because sin 40 = cos 50.
    assert!(close(d.lock_half_angle(), deg(40.0), 1e-12));
    let phi = deg(40.0);
    let (a, b, c) = (
        pos(&d, Node::A, phi),
        pos(&d, Node::B, phi),
        pos(&d, Node::C, phi),
    );
    let (g, i, o) = (
        pos(&d, Node::G, phi),
        pos(&d, Node::I, phi),
        pos(&d, Node::O, phi),
    );
    // 80° between the scissors L1 (G->C) and L2 (I->A).
    assert!(close(angle_deg(c - g, a - i), 80.0, 1e-12));
    // The chord is straight: B on the line A-C (at its midpoint, by symmetry).
    assert!((b - a).cross(&(c - a)).norm() <= 1e-12 * (c - a).norm_squared());
    assert!((b - (a + c) / 2.0).norm() <= 1e-12);
    assert!(close((b - a).norm(), 2.545 * deg(40.0).tan(), 1e-12));
    // The paper's 50°: between the diagonal L1 and the (now horizontal) chord L3 (A->B), i.e.
    // the complement of the half scissor angle. At corner C it is the angle between L1 (towards
    // O) and the chord half L4 (towards B); at corner A between L2 and L3.
    assert!(close(angle_deg(c - g, b - a), 50.0, 1e-12));
    assert!(close(angle_deg(o - c, b - c), 50.0, 1e-12));
    assert!(close(angle_deg(o - a, b - a), 50.0, 1e-12));
    // At the lock the height between the chords is the paper's 5.09 m, and the paper's eqs.
    // 5-6 (L sqrt(2(1 + cos theta)), L = L7) is that same height: 2 L7 cos 40°.
    assert!(close(d.height_between_chords(phi), 5.09, 1e-12));
    assert!(close((a - g).norm(), 5.09, 1e-12));
    let l7 = d.side;
    assert!(close(
        l7 * (2.0 * (1.0 + deg(80.0).cos())).sqrt(),
        5.09,
        1e-12
    ));
    assert!(close(d.overall_height(phi).unwrap(), 5.09, 1e-12));
    // Beyond the lock the chords cannot reach.
    assert!(d.node_position(Node::B, deg(40.5)).is_err());
}

#[test]
fn stowed_angle_and_widths() {
    let d = TsdamDimensions::from_paper();
    let phi = deg(PAPER_STOWED_SCISSOR_DEG / 2.0);
    let (a, c) = (pos(&d, Node::A, phi), pos(&d, Node::C, phi));
    let (g, i) = (pos(&d, Node::G, phi), pos(&d, Node::I, phi));
    assert!(close(angle_deg(c - g, a - i), 12.54, 1e-12));
    // W = 3a sin phi between the edge lines; 2a sin phi between the corners.
    let a_half = 5.09 / deg(50.0).sin() / 2.0;
    let (e, q) = (pos(&d, Node::E, phi), pos(&d, Node::Q, phi));
    let (e2, q2) = (pos(&d, Node::E2, phi), pos(&d, Node::Q2, phi));
    assert!(close(q.x - e.x, 3.0 * a_half * phi.sin(), 1e-12));
    assert!(close(d.width(phi), q.x - e.x, 1e-12));
    assert!(close(q2.x - e2.x, d.width(phi), 1e-12));
    assert!(close(d.corner_width(phi), c.x - a.x, 1e-12));
    // Both edges are vertical lines of height a cos phi.
    assert!(close(e.x, e2.x, 1e-15) && close(q.x, q2.x, 1e-15));
    assert!(close(e.z - e2.z, a_half * phi.cos(), 1e-12));
    assert!(close(d.edge_height(phi), q.z - q2.z, 1e-12));
    // Knees fold outward when stowing: B above the top corners, H below the bottom ones.
    let (b, h) = (pos(&d, Node::B, phi), pos(&d, Node::H, phi));
    assert!(b.z > a.z && h.z < g.z);
    assert!(close(d.overall_height(phi).unwrap(), b.z - h.z, 1e-12));
}

#[test]
fn ring_polygon_closes() {
    let d = TsdamDimensions::from_paper();
    for n in [3usize, 12, 18, 24] {
        for phi in [deg(6.27), deg(25.0), deg(40.0)] {
            let r = d.ring_radius(n, phi).unwrap();
            let alpha = std::f64::consts::TAU / n as f64;
            // Unit k's right edge (local x = +W/2) turned by k alpha meets unit k+1's left
            // edge (local x = -W/2) turned by (k+1) alpha: the polygon of side W closes.
            let w = d.width(phi);
            let right = Vector3::new(r, w / 2.0, 0.0);
            let left = Vector3::new(r, -w / 2.0, 0.0);
            let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), alpha);
            assert!((rot * left - right).norm() <= 1e-12 * r);
            assert!(close(
                right.norm(),
                d.ring_vertex_radius(n, phi).unwrap(),
                1e-12
            ));
        }
    }
    // Deployed 12-unit ring across its vertices: 2 (W/2)/sin 15° with W = 3a sin 40°.
    let phi = deg(40.0);
    let w = 3.0 * (5.09 / deg(50.0).sin() / 2.0) * phi.sin();
    assert!(close(
        2.0 * d.ring_vertex_radius(12, phi).unwrap(),
        w / deg(15.0).sin(),
        1e-12
    ));
}

proptest! {
    #![proptest_config(config(256))]

    /// For every generic phi the bars keep their lengths, the nodes along a bar stay on it at
    /// their quarter points, and the chords span the corners: the lattice really is the
    /// linkage it claims to be.
    #[test]
    fn bars_are_rigid_for_every_phi(phi in 0.01f64..0.698) {
        let d = TsdamDimensions::from_paper();
        for (link, nodes) in BARS {
            let len = d.link(link).unwrap();
            let first = pos(&d, nodes[0], phi);
            let last = pos(&d, nodes[nodes.len() - 1], phi);
            prop_assert!(close((last - first).norm(), len, 1e-12), "L{link}");
            let steps = (nodes.len() - 1) as f64;
            for (s, &node) in nodes.iter().enumerate() {
                let on_bar = first + (last - first) * (s as f64 / steps);
                prop_assert!((pos(&d, node, phi) - on_bar).norm() <= 1e-12, "L{link} {node:?}");
            }
        }
        // All nodes stay in the plane y = 0 and the unit stays symmetric about X = 0 in the
        // sense of the 180° turn about Y (A <-> I, C <-> G, B <-> H, E <-> Q2, E2 <-> Q).
        for (p, q) in [(Node::A, Node::I), (Node::C, Node::G), (Node::B, Node::H),
                       (Node::E, Node::Q2), (Node::E2, Node::Q), (Node::M, Node::L)] {
            let (pp, qq) = (pos(&d, p, phi), pos(&d, q, phi));
            prop_assert!((pp + qq).norm() <= 1e-12 && pp.y == 0.0);
        }
    }
}

#[test]
fn dual_numbers_give_the_velocities_per_unit_phi_rate() {
    use num_dual::Dual64;
    // The same code in dual numbers: d/dphi of the closed forms, differentiated by hand.
    let f = TsdamDimensions::from_paper();
    let d = TsdamDimensions::new(
        Dual64::from(f.height),
        Dual64::from(f.scissor_angle),
        Dual64::from(f.chord_angle),
    )
    .unwrap();
    let phi = deg(25.0);
    let x = Dual64::new(phi, 1.0);
    let a = f.a();
    assert!(close(d.width(x).eps, 3.0 * a * phi.cos(), 1e-14));
    assert!(close(d.edge_height(x).eps, -a * phi.sin(), 1e-14));
    // Edge node Q (2,-1): x = 3(a/2) sin phi, z = (a/2) cos phi.
    let q = d.node_position(Node::Q, x).unwrap();
    assert!(close(q.x.eps, 1.5 * a * phi.cos(), 1e-14));
    assert!(close(q.z.eps, -0.5 * a * phi.sin(), 1e-14));
    // Knee B: z = a cos phi + rise, rise' = -a^2 sin phi cos phi / rise.
    let rise = (f.chord.powi(2) - (a * phi.sin()).powi(2)).sqrt();
    let b = d.node_position(Node::B, x).unwrap();
    let want = -a * phi.sin() - a * a * phi.sin() * phi.cos() / rise;
    assert!(close(b.z.eps, want, 1e-13));
    // Ring radius r = (W/2)/tan(pi/N): r' = (W'/2)/tan(pi/N).
    let r = d.ring_radius(12, x).unwrap();
    assert!(close(r.eps, 1.5 * a * phi.cos() / deg(15.0).tan(), 1e-13));
}
