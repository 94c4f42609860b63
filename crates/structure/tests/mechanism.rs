//! A stiffness that is singular (a mechanism) is refused with the motions it leaves, never
//! solved into garbage. Counts by hand in each case.

use nalgebra::Vector3;
use screwkit_structure::model::{ALL, PINNED, rotation_about};
use screwkit_structure::{
    BeamTheory, Element, Freedom, LoadCase, Material, ModalOptions, Model, NodeId, Section,
    StructureError, modal, solve_static,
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

fn mechanism(
    r: Result<impl std::fmt::Debug, StructureError>,
) -> (usize, Vec<Vec<Freedom>>, String) {
    match r {
        Err(e @ StructureError::Mechanism { .. }) => {
            let text = e.to_string();
            let StructureError::Mechanism { count, motions } = e else {
                unreachable!()
            };
            (
                count,
                motions
                    .into_iter()
                    .map(|m| m.freedoms.into_iter().map(|f| f.0).collect())
                    .collect(),
                text,
            )
        }
        other => panic!("expected a mechanism, got {other:?}"),
    }
}

#[test]
fn an_unsupported_beam_has_six_rigid_motions() {
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(1.0, 0.5, 0.0));
    m.add_member(a, b, 5, &el()).unwrap();
    m.add_case(LoadCase::new("p").force(b, Vector3::z()))
        .unwrap();
    let (count, _, text) = mechanism(solve_static(&m));
    assert_eq!(count, 6, "{text}");
    assert!(text.contains("6 independent motions"), "{text}");
}

#[test]
fn a_beam_pinned_at_both_ends_spins_about_its_axis() {
    // Translations held at both ends: the only motion left is the rigid spin about the axis,
    // which moves every node's rx.
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(2.0, 0.0, 0.0));
    m.add_member(a, b, 4, &el()).unwrap();
    m.support(a, PINNED).unwrap();
    m.support(b, PINNED).unwrap();
    m.add_case(LoadCase::new("p").force(NodeId(2), Vector3::z()))
        .unwrap();
    let (count, motions, text) = mechanism(solve_static(&m));
    assert_eq!(count, 1, "{text}");
    assert!(
        motions[0]
            .iter()
            .all(|f| matches!(f, Freedom::Node { dof: 3, .. })),
        "{text}"
    );
    assert_eq!(motions[0].len(), 5, "all five nodes spin: {text}");
    // The same refusal from the modal analysis at zero shift.
    let (count, _, _) = mechanism(modal(&m, &ModalOptions::default()));
    assert_eq!(count, 1);
    // Holding the spin at one end makes it a structure.
    m.support(a, [false, false, false, true, false, false])
        .unwrap();
    assert!(solve_static(&m).is_ok());
}

#[test]
fn a_planar_four_bar_of_beams_moves_through_its_joints() {
    // Ground pivots O2 (0,0) and O4 (1,0); crank to A (0,0.5), coupler to B (1,0.5), rocker
    // back: a parallelogram. Revolute joints about z are links releasing rz. One mechanism (the
    // four-bar's motion), named by the joints' released freedoms.
    let mut m = Model::new();
    let p = |x: f64, y: f64| Vector3::new(x, y, 0.0);
    let o2 = m.add_node(p(0.0, 0.0));
    let o4 = m.add_node(p(1.0, 0.0));
    m.support(o2, ALL).unwrap();
    m.support(o4, ALL).unwrap();
    let bar = |m: &mut Model, a: Vector3<f64>, b: Vector3<f64>| {
        let na = m.add_node(a);
        let nb = m.add_node(b);
        m.add_member(na, nb, 2, &el()).unwrap();
        (na, nb)
    };
    let (c0, c1) = bar(&mut m, p(0.0, 0.0), p(0.0, 0.5));
    let (k0, k1) = bar(&mut m, p(0.0, 0.5), p(1.0, 0.5));
    let (r0, r1) = bar(&mut m, p(1.0, 0.5), p(1.0, 0.0));
    let z = || vec![rotation_about(Vector3::z())];
    m.add_link(o2, c0, z()).unwrap();
    m.add_link(c1, k0, z()).unwrap();
    m.add_link(k1, r0, z()).unwrap();
    m.add_link(o4, r1, z()).unwrap();
    m.add_case(LoadCase::new("p").force(k0, Vector3::x()))
        .unwrap();
    let (count, motions, text) = mechanism(solve_static(&m));
    assert_eq!(count, 1, "{text}");
    let links: Vec<usize> = motions[0]
        .iter()
        .filter_map(|f| match f {
            Freedom::Link { link, .. } => Some(link.0),
            _ => None,
        })
        .collect();
    assert_eq!(links.len(), 4, "all four joints turn: {text}");
    assert!(text.contains("link 0 freedom 0"), "{text}");
    // Locking one joint (no release) makes it a structure.
    m.links[1].released.clear();
    assert!(solve_static(&m).is_ok());
}
