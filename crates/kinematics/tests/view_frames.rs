//! The 3D view's frames ([`screwkit_kinematics::view_frames`]) of the reference study: the
//! bars of `bodies` at the sweep's samples, a joint's two sites one vertex only while they stay
//! together.

use screwkit_kinematics::view_frames::MAX_FRAMES;
use screwkit_kinematics::{ReferenceStudy, StudyOptions};
use screwkit_test_support::load_graph;

fn vertex(v: &screwkit_kinematics::view_frames::ViewFrames, name: &str) -> Vec<usize> {
    (0..v.vertex_names.len())
        .filter(|&i| v.vertex_names[i].split(", ").any(|s| s == name))
        .collect()
}

#[test]
fn the_four_bar_at_its_sweep() {
    let m = load_graph("four-bar.toml", &[]);
    let study = ReferenceStudy::compute(&m, &StudyOptions::default()).unwrap();
    let sweep = study.sweep.as_ref().unwrap();
    let view = study.view.expect("a view");
    assert_eq!(view.frames.len(), MAX_FRAMES.min(sweep.samples.len()));
    assert_eq!(view.ground, Some(m.ground));
    // Revolute joints keep their two sites together: O2, A, B, O4 and the point P.
    assert_eq!(view.vertex_names, ["O2", "O4", "A", "B", "P"]);
    let names: Vec<&str> = view.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["frame", "crank", "coupler", "rocker"]);
    // The coupler carries A, B and P off one line: a rigid triangle.
    assert_eq!(view.bodies[2].segments.len(), 3);
    let (a, p) = (vertex(&view, "A")[0], vertex(&view, "P")[0]);
    let frames_inputs: Vec<f64> = view.frames.iter().map(|f| f.values[0]).collect();
    for f in &view.frames {
        let s = sweep
            .samples
            .iter()
            .find(|s| s.input == f.values[0])
            .expect("a frame is a sample");
        let j = m.joints.iter().position(|j| j.id == "A").unwrap();
        assert!((f.positions[a] - s.joints[j]).norm() < 1e-12);
        assert!((f.positions[p] - s.points[0].0).norm() < 1e-12);
    }
    assert_eq!(
        frames_inputs.first(),
        sweep.samples.first().map(|s| &s.input)
    );
    assert_eq!(frames_inputs.last(), sweep.samples.last().map(|s| &s.input));
}

#[test]
fn a_slider_and_its_guide_part() {
    let m = load_graph("slider-crank.toml", &[]);
    let study = ReferenceStudy::compute(&m, &StudyOptions::default()).unwrap();
    let view = study.view.expect("a view");
    // The prismatic joint's two sites separate as the slider runs: two vertices named S …
    assert_eq!(vertex(&view, "S").len(), 2, "{:?}", view.vertex_names);
    // … while every revolute joint is one.
    for id in ["O", "A", "B"] {
        assert_eq!(vertex(&view, id).len(), 1, "{id}: {:?}", view.vertex_names);
    }
}

#[test]
fn a_mechanism_without_a_sweep_is_drawn_at_its_reference() {
    let m = load_graph("spatial-4r-generic.toml", &[]);
    let study = ReferenceStudy::compute(&m, &StudyOptions::default()).unwrap();
    assert!(study.sweep.is_err());
    let view = study.view.expect("a view");
    assert_eq!(view.frames.len(), 1);
    assert!(view.quantities.is_empty());
    let at = m.joint_positions::<f64>(&m.param_values_f64()).unwrap();
    for (j, joint) in m.joints.iter().enumerate() {
        let v = vertex(&view, &joint.id);
        assert_eq!(v.len(), 1, "{}", joint.id);
        assert!((view.frames[0].positions[v[0]] - at[j]).norm() < 1e-12);
    }
}
