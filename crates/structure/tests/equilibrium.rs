//! Equilibrium-matrix counts (Pellegrino & Calladine 1986) for structures counted by hand.
//! Planar counts by Maxwell's rule in the form freedoms − unknowns = m − s (Calladine 1978):
//! each joint's master node has 3 in-plane freedoms and each further bar end there one released
//! rotation, supports remove theirs, each bar carries 3 in-plane internal forces (N and two end
//! moments); the rank then tells m and s apart. Spatial counts by the screw mobility of the
//! same loops (6 per closed loop minus the rank of the joints' screws).

use nalgebra::Vector3;
use screwkit_structure::model::{ALL, rotation_about};
use screwkit_structure::{
    BeamTheory, Element, EquilibriumAnalysis, EquilibriumOptions, Freedom, Material, Model, NodeId,
    Section, equilibrium,
};

fn el() -> Element {
    Element {
        nodes: [NodeId(0), NodeId(0)],
        section: Section::tube(0.03, 0.002).unwrap(),
        material: Material::named("al7075-t6").unwrap(),
        theory: BeamTheory::Timoshenko,
        reference: None,
    }
}

/// Bars between points in the plane z = 0, one element each, pinned (revolute about z) at
/// every joint: each bar has its own end nodes; at a joint the first bar's node is the master
/// and the others follow it releasing rz. A grounded joint gets a fixed ground node as master.
/// Returns the model and each joint's master node.
fn pin_jointed(
    points: &[(f64, f64)],
    bars: &[(usize, usize)],
    grounded: &[usize],
) -> (Model, Vec<NodeId>) {
    let mut m = Model::new();
    let mut ends: Vec<Vec<NodeId>> = vec![Vec::new(); points.len()];
    for &g in grounded {
        let n = m.add_node(Vector3::new(points[g].0, points[g].1, 0.0));
        m.support(n, ALL).unwrap();
        ends[g].push(n);
    }
    for &(a, b) in bars {
        let na = m.add_node(Vector3::new(points[a].0, points[a].1, 0.0));
        let nb = m.add_node(Vector3::new(points[b].0, points[b].1, 0.0));
        m.add_element(Element {
            nodes: [na, nb],
            ..el()
        })
        .unwrap();
        ends[a].push(na);
        ends[b].push(nb);
    }
    let mut masters = Vec::new();
    for e in &ends {
        for s in &e[1..] {
            m.add_link(e[0], *s, vec![rotation_about(Vector3::z())])
                .unwrap();
        }
        masters.push(e[0]);
    }
    (m, masters)
}

const PLANAR: EquilibriumOptions = EquilibriumOptions {
    tolerance: 1e-9,
    planar: true,
    par: screwkit_structure::Par::Seq,
};

fn counts(a: &EquilibriumAnalysis) -> (usize, usize) {
    assert!(
        a.gap.is_none_or(|g| g > 1e6),
        "ill-defined rank: gap {:?}",
        a.gap
    );
    (a.mechanisms, a.self_stress_states)
}

/// A pin and a roller in the plane, uz at every joint out of it (3-2-1 over all).
fn simple_supports(m: &mut Model, masters: &[NodeId]) {
    m.support(masters[0], [true, true, true, false, false, false])
        .unwrap();
    m.support(masters[1], [false, true, true, false, false, false])
        .unwrap();
    for n in &masters[2..] {
        m.support(*n, [false, false, true, false, false, false])
            .unwrap();
    }
}

#[test]
fn pinned_triangle_is_statically_determinate() {
    // Freedoms 3 masters × 3 + 3 releases − 3 supports = 9, unknowns 3 bars × 3 = 9, full
    // rank: m = 0, s = 0.
    let (mut m, masters) = pin_jointed(
        &[(0.0, 0.0), (2.0, 0.0), (1.0, 1.5)],
        &[(0, 1), (1, 2), (2, 0)],
        &[],
    );
    simple_supports(&mut m, &masters);
    let a = equilibrium(&m, &PLANAR).unwrap();
    assert_eq!((a.rows, a.unknowns), (9, 9));
    assert_eq!(counts(&a), (0, 0));
    // In space the revolute joints still transmit the out-of-plane moments: the closed loop
    // of three bars keeps 6 − 3 = 3 redundant constraints (a planar 3R loop's screws span 3),
    // with the out-of-plane rigid motions held by uz at the three joints.
    let a = equilibrium(&m, &EquilibriumOptions::default()).unwrap();
    assert_eq!(counts(&a), (0, 3));
}

#[test]
fn square_with_one_and_two_diagonals() {
    let p = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let sides = [(0, 1), (1, 2), (2, 3), (3, 0)];
    // One diagonal: freedoms 4·3 + 6 releases − 3 = 15 = 5 bars × 3: determinate.
    let mut bars = sides.to_vec();
    bars.push((0, 2));
    let (mut m, masters) = pin_jointed(&p, &bars, &[]);
    simple_supports(&mut m, &masters);
    let a = equilibrium(&m, &PLANAR).unwrap();
    assert_eq!((a.rows, a.unknowns), (15, 15));
    assert_eq!(counts(&a), (0, 0));
    // Two (crossing, unconnected) diagonals: 17 freedoms, 18 unknowns: one state of
    // self-stress, sides in one sense and diagonals in the other, |N_d| = √2 |N_s| (joint
    // equilibrium at a corner: N_s + N_d cos 45° = 0), and no bending.
    bars.push((1, 3));
    let (mut m, masters) = pin_jointed(&p, &bars, &[]);
    simple_supports(&mut m, &masters);
    let a = equilibrium(&m, &PLANAR).unwrap();
    assert_eq!((a.rows, a.unknowns), (17, 18));
    assert_eq!(counts(&a), (0, 1));
    let t = &a.self_stress[0];
    let axial = |e: usize| {
        let k = a
            .column_names
            .iter()
            .position(|&(id, u)| id.0 == e && u == 0)
            .unwrap();
        t[k]
    };
    let side = axial(0);
    for e in 0..4 {
        assert!((axial(e) - side).abs() < 1e-9 * side.abs(), "side {e}");
    }
    for e in 4..6 {
        assert!(
            (axial(e) + 2f64.sqrt() * side).abs() < 1e-9 * side.abs(),
            "diagonal {e}"
        );
    }
    for (k, &(_, u)) in a.column_names.iter().enumerate() {
        if u != 0 {
            assert!(t[k].abs() < 1e-9, "a pinned frame carries no end moment");
        }
    }
}

#[test]
fn four_bars_pinned_in_a_square_are_a_mechanism() {
    // Freedoms 12 + 4 releases − 3 = 13, unknowns 12, rank 12: one mechanism (the square
    // shears into a rhombus), no self-stress.
    let p = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let (mut m, masters) = pin_jointed(&p, &[(0, 1), (1, 2), (2, 3), (3, 0)], &[]);
    simple_supports(&mut m, &masters);
    let a = equilibrium(&m, &PLANAR).unwrap();
    assert_eq!(counts(&a), (1, 0));
}

#[test]
fn grounded_four_bar_linkage() {
    // Crank O2–A, coupler A–B, rocker B–O4 on ground pivots O2, O4 (a parallelogram).
    // Planar: m = 1, s = 0. Spatial: mobility 1 and 6 − 3 = 3 redundant constraints, as the
    // screw matrix of a planar 4R loop has rank 3.
    let p = [(0.0, 0.0), (0.0, 0.6), (1.0, 0.6), (1.0, 0.0)];
    let (m, _) = pin_jointed(&p, &[(0, 1), (1, 2), (2, 3)], &[0, 3]);
    let a = equilibrium(&m, &PLANAR).unwrap();
    assert_eq!(counts(&a), (1, 0));
    // The mechanism: crank and rocker turn alike (parallelogram), read from the released
    // freedoms at the ground pivots (links 0 and 3: the crank's and the rocker's end there).
    let u = &a.mechanism_modes[0];
    let released = |link: usize| {
        let k = a
            .row_names
            .iter()
            .position(|f| matches!(f, Freedom::Link { link: l, .. } if l.0 == link))
            .unwrap();
        u[k]
    };
    let (crank, rocker) = (released(0), released(m.links.len() - 1));
    assert!(crank.abs() > 1e-3, "the crank turns");
    assert!(
        (crank - rocker).abs() < 1e-9 * crank.abs(),
        "{crank} vs {rocker}"
    );
    let a = equilibrium(&m, &EquilibriumOptions::default()).unwrap();
    assert_eq!(counts(&a), (1, 3));
    // Second method: the stiffness of the same model is singular with one motion.
    let mut m = m;
    m.add_case(screwkit_structure::LoadCase::new("p").force(NodeId(1), Vector3::x()))
        .unwrap();
    match screwkit_structure::solve_static(&m) {
        Err(screwkit_structure::StructureError::Mechanism { count, .. }) => assert_eq!(count, 1),
        other => panic!("expected a mechanism, got {other:?}"),
    }
}

#[test]
fn fixed_base_portal_with_rigid_joints() {
    // Two columns and a beam rigidly joined, both bases fixed: one closed loop through the
    // ground with no freedoms, six redundant constraints; four elements a member change
    // nothing (interior nodes add as many rows as their elements add columns).
    for divisions in [1, 4] {
        let mut m = Model::new();
        let pts = [(0.0, 0.0), (0.0, 3.0), (4.0, 3.0), (4.0, 0.0)];
        let n: Vec<NodeId> = pts
            .iter()
            .map(|&(x, z)| m.add_node(Vector3::new(x, 0.0, z)))
            .collect();
        for w in n.windows(2) {
            m.add_member(w[0], w[1], divisions, &el()).unwrap();
        }
        m.support(n[0], ALL).unwrap();
        m.support(n[3], ALL).unwrap();
        let a = equilibrium(&m, &EquilibriumOptions::default()).unwrap();
        assert_eq!(counts(&a), (0, 6), "{divisions} elements a member");
        assert_eq!(a.unknowns - a.rows, 6);
    }
}

#[test]
fn a_coupled_planar_problem_is_refused() {
    // A bar out of the plane z = 0 couples in- and out-of-plane problems.
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(1.0, 0.0, 1.0));
    m.add_element(Element {
        nodes: [a, b],
        ..el()
    })
    .unwrap();
    m.support(a, ALL).unwrap();
    let e = equilibrium(&m, &PLANAR).unwrap_err().to_string();
    assert!(e.contains("not a planar problem"), "{e}");
}
