//! Linear statics against closed forms of beam theory. Frame elements with consistent loads are
//! exact at the nodes for these cases (the element stiffness is the exact static one), so the
//! tolerances are roundoff-level (1e-9 relative) unless stated.

use nalgebra::Vector3;
use screwkit_structure::model::{ALL, PINNED};
use screwkit_structure::{
    BeamTheory, Element, LoadCase, Material, Model, NodeId, Section, solve_static,
};

fn al() -> Material {
    Material::named("al7075-t6").unwrap()
}

fn template(section: Section, theory: BeamTheory) -> Element {
    Element {
        nodes: [NodeId(0), NodeId(0)],
        section,
        material: al(),
        theory,
        reference: None,
    }
}

/// A cantilever from the origin along `axis` (unit), fixed at the root, `n` elements.
fn cantilever(axis: Vector3<f64>, l: f64, n: usize, el: &Element) -> (Model, NodeId) {
    let mut m = Model::new();
    let root = m.add_node(Vector3::zeros());
    let tip = m.add_node(axis * l);
    m.add_member(root, tip, n, el).unwrap();
    m.support(root, ALL).unwrap();
    (m, tip)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn cantilever_tip_load_euler_bernoulli_and_timoshenko() {
    // Tip deflection PL³/3EI (Euler–Bernoulli), plus the shear part PL/κGA for Timoshenko
    // (Timoshenko & Gere, *Mechanics of Materials*, §9.11); tip slope PL²/2EI in both.
    // An oblique axis checks the transformation; a stubby tube (L/D = 5) makes the shear part
    // 3 % of the total so a missing or wrong Φ shows.
    let axis = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let across = Vector3::new(2.0, -2.0, 1.0) / 3.0; // ⟂ axis
    let (l, p) = (0.2, 150.0);
    let s = Section::tube(0.04, 0.005).unwrap();
    let (e, g) = (al().e, al().shear_modulus());
    for theory in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
        let (mut m, tip) = cantilever(axis, l, 4, &template(s, theory));
        m.add_case(LoadCase::new("tip").force(tip, across * p))
            .unwrap();
        let sol = &solve_static(&m).unwrap()[0];
        let d = sol.displacements[tip.0];
        let u = Vector3::new(d[0], d[1], d[2]);
        let bending = p * l.powi(3) / (3.0 * e * s.iy());
        let shear = p * l / (s.shear_coefficient(al().nu).unwrap() * g * s.area());
        let expected = match theory {
            BeamTheory::EulerBernoulli => bending,
            BeamTheory::Timoshenko => bending + shear,
        };
        assert!(
            rel(u.dot(&across), expected) < 1e-9,
            "{theory:?}: {} vs {expected}",
            u.dot(&across)
        );
        assert!(u.dot(&axis).abs() < 1e-9 * expected, "no axial motion");
        // Slope: rotation about axis × across, magnitude PL²/2EI.
        let w = Vector3::new(d[3], d[4], d[5]);
        assert!(rel(w.dot(&axis.cross(&across)), p * l * l / (2.0 * e * s.iy())) < 1e-9);
        // Reactions by statics: force −P, moment −(L axis) × P at the root.
        let (node, r) = sol.reactions[0];
        assert_eq!(node, NodeId(0));
        let rf = Vector3::new(r[0], r[1], r[2]);
        let rm = Vector3::new(r[3], r[4], r[5]);
        assert!((rf + across * p).norm() < 1e-9 * p);
        assert!((rm + (axis * l).cross(&(across * p))).norm() < 1e-9 * p * l);
        // Root stress: σ = M c / I with M = P L (no torsion, no axial force).
        let sigma = sol.stresses[0].unwrap();
        assert_eq!(sigma.end, 0);
        assert!(rel(sigma.von_mises, p * l * 0.02 / s.iy()) < 1e-9);
        assert!(sol.residual < 1e-12, "residual {}", sol.residual);
    }
}

#[test]
fn cantilever_under_self_weight() {
    // Uniform load q = ρAg: tip deflection qL⁴/8EI (Euler–Bernoulli), + qL²/2κGA (Timoshenko:
    // the shear force qx integrated over the length). Consistent loads make nodal values exact.
    let (l, g0) = (1.5, 9.80665);
    let s = Section::solid(0.03).unwrap();
    let mat = al();
    let q = mat.rho * s.area() * g0;
    for theory in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
        let (mut m, tip) = cantilever(Vector3::x(), l, 6, &template(s, theory));
        m.add_case(LoadCase::new("1g").acceleration(Vector3::new(0.0, 0.0, -g0)))
            .unwrap();
        let sol = &solve_static(&m).unwrap()[0];
        let w = -sol.displacements[tip.0][2];
        let mut expected = q * l.powi(4) / (8.0 * mat.e * s.iy());
        if theory == BeamTheory::Timoshenko {
            expected += q * l * l
                / (2.0 * s.shear_coefficient(mat.nu).unwrap() * mat.shear_modulus() * s.area());
        }
        assert!(rel(w, expected) < 1e-9, "{theory:?}: {w} vs {expected}");
        // The root carries the whole weight and its moment qL²/2.
        let r = sol.reactions[0].1;
        assert!(rel(r[2], q * l) < 1e-9);
        assert!(rel(r[4].abs(), q * l * l / 2.0) < 1e-9);
    }
}

#[test]
fn torsion_and_axial_load() {
    // Twist TL/GJ and extension PL/EA of a shaft (elementary strength of materials).
    let (l, t, p) = (0.8, 12.0, 5000.0);
    let s = Section::tube(0.05, 0.003).unwrap();
    let axis = Vector3::new(0.0, 0.6, 0.8);
    let (mut m, tip) = cantilever(axis, l, 3, &template(s, BeamTheory::Timoshenko));
    m.add_case(LoadCase::new("torque").moment(tip, axis * t))
        .unwrap();
    m.add_case(LoadCase::new("pull").force(tip, axis * p))
        .unwrap();
    let sol = solve_static(&m).unwrap();
    let d = sol[0].displacements[tip.0];
    let twist = Vector3::new(d[3], d[4], d[5]).dot(&axis);
    assert!(rel(twist, t * l / (al().shear_modulus() * s.torsion_constant())) < 1e-9);
    // Shear stress of torsion Tc/J → von Mises √3 τ.
    let vm = sol[0].stresses[0].unwrap().von_mises;
    assert!(rel(vm, 3f64.sqrt() * t * 0.025 / s.torsion_constant()) < 1e-9);
    let d = sol[1].displacements[tip.0];
    let stretch = Vector3::new(d[0], d[1], d[2]).dot(&axis);
    assert!(rel(stretch, p * l / (al().e * s.area())) < 1e-9);
    // End forces in local axes: tension N = P along the element (forces on the element).
    let f = sol[1].end_forces[0];
    assert!(rel(f[6], p) < 1e-9 && rel(-f[0], p) < 1e-9);
}

#[test]
fn fixed_base_portal_frame_under_a_lateral_load() {
    // Slope-deflection (e.g. Hibbeler, *Structural Analysis*, §11.5), axial deformation
    // neglected. Columns of height h (EIc), beam of span L (EIb), lateral load H at the top.
    // With kc = EIc/h, kb = EIb/L, by antisymmetry the top rotations are equal (θ):
    //   joint B:  2kc(2θ − 3Δ/h) + 6kb θ = 0
    //   storey shear: each column carries (M_top + M_base)/h = 2kc(6Δ/h − 3θ)/h, two sum to H
    // giving Δ = H h² (2kc + 3kb) / (12 kc (kc + 6kb)),  θ = 3kc Δ / (h (2kc + 3kb)),
    // and the base moment M_A = 2kc(3Δ/h − θ). Checks: kb → ∞ gives Hh³/24EIc (two
    // fixed-fixed columns), kb → 0 gives Hh³/6EIc (two cantilevers).
    // The closed form neglects axial deformation. The beam's stretch under the shear it passes
    // on (H/2) moves B and C oppositely by ≈ HL/4EA, so the sway is taken as the mean of B and
    // C, which cancels it; what is left is 4e-6 (measured): tolerance 1e-5.
    let (h, l, hh) = (3.0, 4.0, 2.0);
    let col = Section::solid(0.010).unwrap();
    let beam = Section::solid(0.014).unwrap();
    let mut m = Model::new();
    let a = m.add_node(Vector3::new(0.0, 0.0, 0.0));
    let b = m.add_node(Vector3::new(0.0, 0.0, h));
    let c = m.add_node(Vector3::new(l, 0.0, h));
    let d = m.add_node(Vector3::new(l, 0.0, 0.0));
    let ec = template(col, BeamTheory::EulerBernoulli);
    let eb = template(beam, BeamTheory::EulerBernoulli);
    m.add_member(a, b, 3, &ec).unwrap();
    m.add_member(b, c, 3, &eb).unwrap();
    m.add_member(c, d, 3, &ec).unwrap();
    m.support(a, ALL).unwrap();
    m.support(d, ALL).unwrap();
    // Out of plane the frame is stable on its own (fixed bases), nothing else to restrain.
    m.add_case(LoadCase::new("wind").force(b, Vector3::new(hh, 0.0, 0.0)))
        .unwrap();
    let sol = &solve_static(&m).unwrap()[0];
    let e = al().e;
    let (kc, kb) = (e * col.iy() / h, e * beam.iy() / l);
    let delta = hh * h * h * (2.0 * kc + 3.0 * kb) / (12.0 * kc * (kc + 6.0 * kb));
    let theta = 3.0 * kc * delta / (h * (2.0 * kc + 3.0 * kb));
    let base = 2.0 * kc * (3.0 * delta / h - theta);
    let (ub, uc) = (sol.displacements[b.0], sol.displacements[c.0]);
    let sway = (ub[0] + uc[0]) / 2.0;
    assert!(rel(sway, delta) < 1e-5, "{sway} vs {delta}");
    // The columns' opposite axial strains tilt the beam by 2·uz/L, 2.5e-5 of θ (measured):
    // the joint rotation is held to 1e-4.
    let turn = (ub[4] + uc[4]) / 2.0;
    assert!(rel(turn, theta) < 1e-4, "{turn} vs {theta}");
    let base_mean = sol.reactions.iter().map(|(_, r)| r[4].abs()).sum::<f64>() / 2.0;
    assert!(
        rel(base_mean, base) < 1e-5,
        "base moment {base_mean} vs {base}"
    );
    let shear: f64 = sol.reactions.iter().map(|(_, r)| -r[0]).sum();
    assert!(rel(shear, hh) < 1e-9, "the bases take the whole shear");
}

#[test]
fn joints_release_what_they_should() {
    // A propped beam: a cantilever whose tip is pinned through a revolute joint (a link that
    // releases the rotation about y) to a fixed post node. Under a central load P on span L
    // the fixed-pinned beam has the tip reaction 5P/16 (Roark, Table 8.1 case 1c), and the
    // joint's released rotation moves, its other freedoms are transmitted.
    let (l, p) = (2.0, 1000.0);
    let s = Section::tube(0.04, 0.003).unwrap();
    let el = template(s, BeamTheory::EulerBernoulli);
    let mut m = Model::new();
    let root = m.add_node(Vector3::zeros());
    let tip = m.add_node(Vector3::new(l, 0.0, 0.0));
    let along = m.add_member(root, tip, 4, &el).unwrap();
    let post = m.add_node(Vector3::new(l, 0.0, 0.0));
    m.add_link(
        post,
        tip,
        vec![screwkit_structure::model::rotation_about(Vector3::y())],
    )
    .unwrap();
    m.support(root, ALL).unwrap();
    m.support(post, PINNED).unwrap();
    m.support(post, [false, false, false, true, true, true])
        .unwrap();
    m.add_case(LoadCase::new("mid").force(along[2], Vector3::new(0.0, 0.0, -p)))
        .unwrap();
    let sol = &solve_static(&m).unwrap()[0];
    let r_post = sol.reactions.iter().find(|(n, _)| *n == post).unwrap().1;
    assert!(rel(r_post[2], 5.0 * p / 16.0) < 1e-9, "{}", r_post[2]);
    assert!(
        r_post[4].abs() < 1e-9 * p * l,
        "the released moment is not carried"
    );
    // Tip slope of the propped beam: PL²/32EI (Roark), carried by the link's freedom.
    let slope = sol.displacements[tip.0][4];
    assert!(rel(slope.abs(), p * l * l / (32.0 * al().e * s.iy())) < 1e-9);
    assert!(sol.displacements[tip.0][2].abs() < 1e-15);
}

#[test]
fn a_rigid_offset_turns_a_force_into_a_torque() {
    // A cantilever along x with a rigid arm of length a (a link without releases) from its tip
    // to a node at (L, a, 0); a vertical force F on the arm's end loads the tip with F and the
    // torque F·a about x: twist F a L/GJ, deflection FL³/3EI + the arm's rigid turn a·twist
    // at the arm's end (superposition, elementary).
    let (l, a, f) = (1.2, 0.3, 40.0);
    let s = Section::tube(0.05, 0.004).unwrap();
    let (mut m, tip) = cantilever(Vector3::x(), l, 4, &template(s, BeamTheory::EulerBernoulli));
    let arm = m.add_node(Vector3::new(l, a, 0.0));
    m.add_link(tip, arm, vec![]).unwrap();
    m.add_case(LoadCase::new("arm").force(arm, Vector3::new(0.0, 0.0, f)))
        .unwrap();
    let sol = &solve_static(&m).unwrap()[0];
    let twist = f * a * l / (al().shear_modulus() * s.torsion_constant());
    let bend = f * l.powi(3) / (3.0 * al().e * s.iy());
    assert!(rel(sol.displacements[tip.0][3], twist) < 1e-9);
    assert!(rel(sol.displacements[tip.0][2], bend) < 1e-9);
    assert!(rel(sol.displacements[arm.0][2], bend + a * twist) < 1e-9);
    assert!(rel(sol.reactions[0].1[3], -f * a) < 1e-9, "root torque");
}
