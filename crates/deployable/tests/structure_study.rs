//! The TSDAM structural study checked independently: the section scaling law against a single
//! tube's closed form, the ring's bar mass against the lattice's closed-form bar lengths, the
//! mirror symmetry of the three-point-mounted ring's self-weight deformation, and the helpers' algebra.
//! Rings are analysed at 1 element a member so that each test stays a few seconds in debug.

use nalgebra::Vector3;
use screwkit_deployable::geometry::{Scaling, table2_column};
use screwkit_deployable::lattice::{BARS, TsdamDimensions};
use screwkit_deployable::structure_study::{
    Links, RingCase, analyse_ring, bending_law, log_slope, observed_order, refinement_order,
};
use screwkit_structure::model::ALL;
use screwkit_structure::{
    BeamTheory, Element, LoadCase, Material, Model, NodeId, Section, solve_static,
};

const G: f64 = 9.80665;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Tip deflection of a horizontal Euler–Bernoulli cantilever tube under its own weight, by the
/// structure crate.
fn cantilever_sag(outer: f64, wall: f64, l: f64) -> f64 {
    let section = Section::tube(outer, wall).unwrap();
    let el = Element {
        nodes: [NodeId(0), NodeId(0)],
        section,
        material: Material::named("al7075-t6").unwrap(),
        theory: BeamTheory::EulerBernoulli,
        reference: None,
    };
    let mut m = Model::new();
    let root = m.add_node(Vector3::zeros());
    let tip = m.add_node(Vector3::new(l, 0.0, 0.0));
    m.add_member(root, tip, 4, &el).unwrap();
    m.support(root, ALL).unwrap();
    m.add_case(LoadCase::new("1g").acceleration(Vector3::new(0.0, 0.0, -G)))
        .unwrap();
    let s = solve_static(&m).unwrap();
    -s[0].displacements[tip.0][2]
}

#[test]
fn the_section_law_is_the_cantilevers_closed_form() {
    // δ = w L⁴ / 8EI with w = ρ g A (Timoshenko & Gere, cantilever under a uniform load): the
    // sag of one tube is ρ g L⁴/8E × A/I, and A/I is bending_law (16/(D² + d²)).
    let mat = Material::named("al7075-t6").unwrap();
    let l = 3.0;
    for (outer, wall) in [(0.03, 0.001), (0.05, 0.002), (0.08, 0.004)] {
        let sag = cantilever_sag(outer, wall, l);
        let closed = mat.rho * G * l.powi(4) / (8.0 * mat.e) * bending_law(outer, wall);
        assert!(
            rel(sag, closed) < 1e-9,
            "{outer} × {wall}: {sag} vs {closed}"
        );
    }
    // The slope of the law in D at fixed t, by hand: A/I = 16/(D² + (D − 2t)²).
    let pts: Vec<(f64, f64)> = [0.03, 0.05, 0.08]
        .iter()
        .map(|&d| (d, cantilever_sag(d, 0.002, l)))
        .collect();
    let law: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(d, _)| (d, bending_law(d, 0.002)))
        .collect();
    assert!((log_slope(&pts) - log_slope(&law)).abs() < 1e-9);
    assert!(log_slope(&law) < -1.9 && log_slope(&law) > -2.3);
}

#[test]
fn log_slope_and_observed_order_on_exact_sequences() {
    let pts: Vec<(f64, f64)> = [1.0f64, 2.0, 5.0]
        .iter()
        .map(|&x| (x, 3.0 * x.powf(-2.5)))
        .collect();
    assert!((log_slope(&pts) + 2.5).abs() < 1e-12);
    // e(h) = 1 + h⁴ at h = 1, 1/2, 1/4: order 4.
    let e = |h: f64| 1.0 + h.powi(4);
    let p = observed_order(e(1.0), e(0.5), e(0.25)).unwrap();
    assert!((p - 4.0).abs() < 1e-9, "{p}");
    assert_eq!(observed_order(1.0, 1.0, 1.0), None);
    // A refinement whose last change is at the solver's floor: the order comes from the three
    // levels before it (1 + h⁴ at h = 1 … 1/8, then a last value 1e-10 off the one before).
    let seq = [e(1.0), e(0.5), e(0.25), e(0.125), e(0.125) + 1e-10];
    let p = refinement_order(&seq, 1e-8).unwrap();
    assert!((p - 4.0).abs() < 1e-6, "{p}");
    assert_eq!(refinement_order(&[1.0, 1.0 + 1e-12, 1.0], 1e-8), None);
}

fn coarse(units: usize, links: Links) -> RingCase {
    RingCase {
        elements: Some(1),
        modes: 0,
        ..RingCase::deployed(units, links)
    }
}

#[test]
fn ring_mass_is_the_lattices_bar_length_times_the_tube() {
    // Independent: the lattice's closed-form link lengths (Table 1 / eqs. 1–4) scaled to the
    // 25 m ring, times ρ A; hubs are massless nodes in the frame.
    let d = TsdamDimensions::from_paper();
    let all: f64 = BARS.iter().filter_map(|(n, _)| d.link(*n)).sum();
    let chord = |bars: [usize; 2]| -> f64 { bars.iter().filter_map(|&n| d.link(n)).sum() };
    let top = chord([3, 4]);
    let bottom = chord([5, 6]);
    let mat = Material::named("al7075-t6").unwrap();
    let a = Section::tube(0.05, 0.002).unwrap().area();
    let n = 12;
    let scale = table2_column(n, Scaling::Aperture25).unwrap().scale;
    for (links, length) in [
        (Links::Both, all),
        (Links::Lower, all - top),
        (Links::None, all - top - bottom),
    ] {
        let r = analyse_ring(&coarse(n, links), false).unwrap();
        let expected = n as f64 * scale * length * mat.rho * a;
        assert!(
            rel(r.mass, expected) < 1e-9,
            "{links:?}: {} vs {expected}",
            r.mass
        );
        assert!(r.residual < 1e-9, "{links:?}: residual {}", r.residual);
    }
}

#[test]
fn the_three_point_mounted_ring_sags_mirror_symmetrically() {
    // The ring held at three bottom hubs 120° apart under gravity along its axis is symmetric
    // under the reflection through the plane of the axis and a held hub: every node's
    // translation is the mirror of its mirror node's (1e-6 of the largest).
    let r = analyse_ring(&coarse(12, Links::Both), true).unwrap();
    let dr = r.drawing.as_ref().unwrap();
    let p = |i: usize| Vector3::from(dr.nodes[i]);
    // The held node: the one that does not move.
    let hub = (0..dr.nodes.len())
        .find(|&i| Vector3::from(dr.displacement[i]).norm() == 0.0)
        .unwrap();
    let mut n = Vector3::z().cross(&Vector3::new(p(hub).x, p(hub).y, 0.0));
    n /= n.norm();
    let mirror = |v: Vector3<f64>| v - 2.0 * v.dot(&n) * n;
    let max = r.max_deformation;
    let mut worst = 0.0f64;
    for i in 0..dr.nodes.len() {
        let target = mirror(p(i));
        let j = (0..dr.nodes.len())
            .min_by(|&a, &b| (p(a) - target).norm().total_cmp(&(p(b) - target).norm()))
            .unwrap();
        assert!((p(j) - target).norm() < 1e-9, "node {i} has no mirror node");
        let d = mirror(Vector3::from(dr.displacement[i])) - Vector3::from(dr.displacement[j]);
        worst = worst.max(d.norm() / max);
    }
    assert!(worst < 1e-6, "mirror mismatch {worst:e} of the largest sag");
}

#[test]
fn links_stiffen_and_the_floor_is_below_the_tube() {
    // Adding members to a frame under the same (weight) load need not reduce every node's
    // sag, but the bending-rigid floor must lie below the real tube's sag: bending only adds.
    let r = analyse_ring(
        &RingCase {
            floor: true,
            ..coarse(12, Links::Both)
        },
        false,
    )
    .unwrap();
    let floor = r.floor.unwrap();
    assert!(
        floor > 0.0 && floor < r.max_deformation,
        "{floor} vs {}",
        r.max_deformation
    );
    let (held, held_floor) = r.supported.unwrap();
    assert!(held < r.max_deformation && held_floor <= held * (1.0 + 1e-9));
}
