//! Linear buckling against closed forms: Euler's columns (pin-pin with the convergence of the
//! mesh, fixed-free, fixed-fixed), the sway buckling of a pinned-base portal frame from its
//! transcendental equation, the scaling law λ ∝ 1/load, and a case in tension.

use nalgebra::Vector3;
use screwkit_structure::{
    BeamTheory, BucklingOptions, Element, LoadCase, Material, Model, NodeId, Section, buckling,
};
use std::f64::consts::PI;

const L: f64 = 2.0;
const P: f64 = 1000.0;

fn al() -> Material {
    Material::named("al7075-t6").unwrap()
}

fn tube() -> Section {
    Section::tube(0.040, 0.002).unwrap()
}

fn template(s: Section) -> Element {
    Element {
        nodes: [NodeId(0), NodeId(0)],
        section: s,
        material: al(),
        theory: BeamTheory::EulerBernoulli,
        reference: None,
    }
}

fn euler_load() -> f64 {
    PI * PI * al().e * tube().iz() / (L * L)
}

/// A column along x from `a` (x = 0) to `b` (x = L) in `n` elements, pushed at `b` by `push`
/// (N, along −x), with the supports `at_a` and `at_b`.
fn column(n: usize, at_a: [bool; 6], at_b: [bool; 6], push: f64) -> Model {
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(L, 0.0, 0.0));
    m.add_member(a, b, n, &template(tube())).unwrap();
    m.support(a, at_a).unwrap();
    m.support(b, at_b).unwrap();
    m.add_case(LoadCase::new("push").force(b, Vector3::new(-push, 0.0, 0.0)))
        .unwrap();
    m
}

const ALL: [bool; 6] = [true; 6];
/// Translations and the twist held: a pin that also stops the member spinning.
const PIN: [bool; 6] = [true, true, true, true, false, false];
/// A roller along x: the transverse translations held.
const ROLLER: [bool; 6] = [false, true, true, false, false, false];
const SLIDE: [bool; 6] = [false, true, true, true, true, true];
const FREE: [bool; 6] = [false; 6];

fn factors(m: &Model, modes: usize) -> Vec<f64> {
    let s = buckling(
        m,
        "push",
        &BucklingOptions {
            modes,
            // Tighter than the default 1e-6: these tests measure the element's error, down to
            // 1e-7, not the iteration's.
            tolerance: 1e-10,
            ..BucklingOptions::default()
        },
    )
    .unwrap();
    for mode in &s.modes {
        assert!(mode.residual < 1e-8, "residual {}", mode.residual);
    }
    s.modes.iter().map(|x| x.load_factor).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

#[test]
fn pinned_column_converges_to_euler() {
    // Euler: P_cr = π²EI/L². The tube's two bending planes are alike, so the lowest load
    // factor is a pair. The cubic element with consistent geometric stiffness is a
    // Rayleigh–Ritz approximation: it bounds P_cr from above, and its error falls as h⁴ (one
    // element: 12EI/L², +21.6 %; two: +0.75 %).
    let exact = euler_load() / P;
    let mut errors = Vec::new();
    for n in [1, 2, 4, 8, 16] {
        let f = factors(&column(n, PIN, ROLLER, P), 2);
        let e = rel(f[0], exact);
        eprintln!(
            "{n} elements: λ = {} (Euler {exact}), relative error {e:.3e}",
            f[0]
        );
        assert!(e > -1e-9, "{n} elements: below Euler's load ({e:e})");
        assert!(rel(f[1], f[0]).abs() < 1e-8, "the pair splits: {f:?}");
        errors.push(e);
    }
    assert!((errors[0] - (12.0 / (PI * PI) - 1.0)).abs() < 1e-6);
    for w in errors.windows(2).skip(1).take(2) {
        let order = (w[0] / w[1]).log2();
        assert!((3.7..=4.3).contains(&order), "order {order}: {errors:?}");
    }
    // Measured 2.06e-6 at 16 elements.
    assert!(errors[4] < 2.5e-6, "16 elements: {}", errors[4]);
}

#[test]
fn cantilever_and_fixed_fixed_columns() {
    // Fixed–free: π²EI/(4L²); fixed–fixed (the far end sliding axially): 4π²EI/L². At 16
    // elements the cantilever is half a pin-pin column of 2L in 32 elements (h⁴ error ≈ 1e-7,
    // tolerance 1e-6); the fixed-fixed mode's half-wave is L/2 long, 8 elements, so its error
    // is the pin-pin column's at 8 elements, 3.3e-5 (tolerance 5e-5).
    let e = euler_load() / P;
    let cantilever = factors(&column(16, ALL, FREE, P), 2);
    assert!(rel(cantilever[0], e / 4.0).abs() < 1e-6, "{cantilever:?}");
    let fixed = factors(&column(16, ALL, SLIDE, P), 2);
    assert!(rel(fixed[0], 4.0 * e).abs() < 5e-5, "{fixed:?}");
}

#[test]
fn load_factor_is_inverse_to_the_load() {
    // K_G is linear in the axial forces, which are linear in the load: λ(2P) = λ(P)/2 exactly
    // but for roundoff.
    let one = factors(&column(6, ALL, FREE, P), 3);
    let two = factors(&column(6, ALL, FREE, 2.0 * P), 3);
    for (a, b) in one.iter().zip(&two) {
        assert!(rel(2.0 * b, *a).abs() < 1e-9, "{one:?} vs {two:?}");
    }
    assert_eq!(one.len(), 3);
    assert!(
        one[2] > one[0],
        "the second pair is above the first: {one:?}"
    );
}

#[test]
fn a_column_in_tension_does_not_buckle() {
    let m = column(4, PIN, ROLLER, -P);
    let s = buckling(&m, "push", &BucklingOptions::default()).unwrap();
    assert!(
        s.modes.is_empty(),
        "{:?}",
        s.modes.first().map(|x| x.load_factor)
    );
    assert_eq!(s.compressed, 0);
    assert!(
        s.axial.iter().all(|&p| (p - P).abs() < 1e-9 * P),
        "{:?}",
        s.axial
    );
}

#[test]
fn an_unknown_case_is_an_error() {
    let m = column(2, PIN, ROLLER, P);
    let e = buckling(&m, "wind", &BucklingOptions::default()).unwrap_err();
    assert!(e.to_string().contains("`push`"), "{e}");
}

/// kh tan(kh) = 6 (I_b/L_b)/(I_c/h): the sway buckling of a portal frame with pinned bases and
/// rigid knees, each column carrying P (Timoshenko & Gere, *Theory of Elastic Stability*, 2nd
/// ed., §2.8; the beam bends in double curvature, a rotational spring 6EI_b/L_b at each knee).
fn portal_sway(ratio: f64) -> f64 {
    let (mut lo, mut hi) = (1e-9, PI / 2.0 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn portal_frame_sway_buckling() {
    // Columns of height h, a beam of span b, one section; in the x–z plane (uy, rx, rz held at
    // every node so it stays planar). Under two equal column loads the beam carries no axial
    // force and the columns exactly −P, as the closed form assumes. What the closed form leaves
    // out: the axial shortening in the mode (the knees' vertical motion), of order P_cr/EA ≈
    // 3e-5 here; with 16 elements a member the mesh's error is far below. Measured −6.9e-5;
    // tolerance 3e-4.
    let (h, b) = (3.0, 4.0);
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let knee_b = m.add_node(Vector3::new(0.0, 0.0, h));
    let knee_c = m.add_node(Vector3::new(b, 0.0, h));
    let d = m.add_node(Vector3::new(b, 0.0, 0.0));
    let t = Element {
        reference: Some(Vector3::y()),
        ..template(tube())
    };
    for (p, q) in [(a, knee_b), (knee_b, knee_c), (knee_c, d)] {
        m.add_member(p, q, 16, &t).unwrap();
    }
    for i in 0..m.nodes.len() {
        m.support(NodeId(i), [false, true, false, true, false, true])
            .unwrap();
    }
    for foot in [a, d] {
        m.support(foot, [true, true, true, true, false, true])
            .unwrap();
    }
    let down = Vector3::new(0.0, 0.0, -P);
    m.add_case(
        LoadCase::new("push")
            .force(knee_b, down)
            .force(knee_c, down),
    )
    .unwrap();
    let s = buckling(
        &m,
        "push",
        &BucklingOptions {
            modes: 2,
            ..BucklingOptions::default()
        },
    )
    .unwrap();
    let kh = portal_sway(6.0 * h / b);
    let exact = kh * kh * al().e * tube().iz() / (h * h) / P;
    let lambda = s.modes[0].load_factor;
    eprintln!(
        "portal: λ = {lambda}, stability-function value {exact}, relative {:.2e}",
        rel(lambda, exact)
    );
    assert!(rel(lambda, exact).abs() < 3e-4, "{lambda} vs {exact}");
    // The mode is the sway: both knees move the same way, by the same amount.
    let shape = &s.modes[0].shape;
    let (xb, xc) = (shape[knee_b.0][0], shape[knee_c.0][0]);
    assert!(xb.abs() > 0.5 && rel(xc, xb).abs() < 1e-3, "{xb} {xc}");
    // The second is the symmetric mode, well above (kh ≈ 4.1 against the sway's ≈ 1.35).
    assert!(s.modes[1].load_factor > 5.0 * lambda);
}
