//! The worked examples of graphs/interop/ against graphs/four-bar.toml, the mechanism they
//! both stand for: the same joints at the same places, the same mobility, and the same
//! positions after a solve.

use screwkit_graph::{Mechanism, Source, Topology, load};
use screwkit_interop::{Format, import};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Kinematics, Mobility};
use screwkit_test_support::{graphs_dir, load_graph};
use std::path::Path;

fn source(rel: &str) -> Source {
    let path = graphs_dir().join(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Source::new(format!("graphs/{rel}"), text)
}

fn imported(model: &str, closures: Option<&str>) -> Mechanism {
    let m = source(model);
    let c = closures.map(source);
    let format = Format::of(Path::new(model), &m.text);
    let out = import(format, &m, c.as_ref()).unwrap_or_else(|e| panic!("{model}: {e:?}"));
    load(&Source::new(m.name.clone(), out.toml.clone()), &[])
        .unwrap_or_else(|e| panic!("{model}: {e:?}\n{}", out.toml))
}

fn mobility(m: &Mechanism) -> usize {
    Mobility::at_reference(
        m,
        &Topology::new(m),
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap()
    .mobility
}

/// Every point's and joint's position after driving `input` to `value` from the reference.
fn solved(m: &Mechanism, input: &str, value: f64) -> Vec<(String, [f64; 3])> {
    let mut k = Kinematics::new(m, &Topology::new(m)).unwrap();
    k.set_inputs(&[input.to_string()]).unwrap();
    let (config, state) = k
        .position_and_motion(&k.reference(), &[value], &[0.0], &[0.0])
        .unwrap_or_else(|e| panic!("{}: {e}", m.file));
    assert!(config.residual < 1e-10);
    let mut out: Vec<(String, [f64; 3])> = m
        .points
        .iter()
        .zip(&state.points)
        .map(|(p, s)| (p.id.clone(), [s.position.x, s.position.y, s.position.z]))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn close(a: &[f64; 3], b: &[f64; 3], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn the_urdf_four_bar_is_the_graph_file() {
    let toml = load_graph("four-bar.toml", &[]);
    let urdf = imported(
        "interop/four-bar.urdf",
        Some("interop/four-bar.closures.toml"),
    );
    // The same bodies and joints, each joint at the same place with the same axis: the rpy
    // chain (with the rocker frame upside down) composes to the TOML's world geometry.
    let mut bodies = urdf.bodies.clone();
    bodies.sort();
    let mut expected = toml.bodies.clone();
    expected.sort();
    assert_eq!(bodies, expected);
    let pt = toml
        .joint_positions::<f64>(&toml.param_values_f64())
        .unwrap();
    let pu = urdf
        .joint_positions::<f64>(&urdf.param_values_f64())
        .unwrap();
    let tt = toml.joint_twists::<f64>(&toml.param_values_f64()).unwrap();
    let tu = urdf.joint_twists::<f64>(&urdf.param_values_f64()).unwrap();
    for (i, j) in toml.joints.iter().enumerate() {
        let k = urdf
            .joint_index(&j.id)
            .unwrap_or_else(|| panic!("joint {}", j.id));
        assert_eq!(urdf.joints[k].kind, j.kind);
        let (a, b) = (pt[i], pu[k]);
        assert!((a - b).norm() < 1e-15, "{}: {a} vs {b}", j.id);
        let (s, t) = (&tt[i][0], &tu[k][0]);
        assert!(
            (s.w - t.w).norm() < 1e-15 && (s.v - t.v).norm() < 1e-15,
            "{}",
            j.id
        );
        let names =
            |m: &Mechanism, j: &screwkit_graph::Joint| j.bodies.map(|b| m.bodies[b].clone());
        assert_eq!(names(&urdf, &urdf.joints[k]), names(&toml, j), "{}", j.id);
    }
    // Hand count: a planar four-bar, 3(n − 1) − 2j = 3·3 − 2·4 = 1.
    assert_eq!(mobility(&urdf), 1);
    assert_eq!(mobility(&toml), 1);
    assert_eq!(urdf.inputs.len(), 1);
    assert_eq!(urdf.joints[urdf.inputs[0]].id, "O2");
    for value in [0.5, -1.0, 2.0] {
        let (a, b) = (solved(&toml, "O2", value), solved(&urdf, "O2", value));
        assert_eq!(a.len(), 1);
        for ((na, pa), (nb, pb)) in a.iter().zip(&b) {
            assert_eq!(na, nb);
            assert!(
                close(pa, pb, 1e-12),
                "{na} at O2 = {value}: {pa:?} vs {pb:?}"
            );
        }
    }
}

#[test]
fn the_mujoco_four_bar_has_mobility_one() {
    let mj = imported("interop/four-bar-connect.xml", None);
    let toml = load_graph("four-bar.toml", &[]);
    // MuJoCo counts the three hinges (nv = 3). Hand count of the screw system: the three
    // hinges and the connect's rotation about z lie in the planar 3-system (rank 3, one
    // dependency: the planar loop's motion); the connect's rotations about x and y at O4 add
    // two independent screws: rank 5 of 6 freedoms, mobility 6 − 5 = 1.
    assert_eq!(mj.freedoms(), 6);
    assert_eq!(mj.loop_count(), 1);
    assert_eq!(mobility(&mj), 1);
    let o4 = mj.joint_index("O4").expect("the connect is joint O4");
    assert_eq!(mj.joints[o4].kind, screwkit_graph::JointKind::Spherical);
    let at = mj.joint_positions::<f64>(&[]).unwrap()[o4];
    assert!(
        (at - nalgebra::Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-15,
        "{at}"
    );
    // The actuator is the input; the site is P on the coupler, where the TOML has it.
    assert_eq!(mj.joints[mj.inputs[0]].id, "O2");
    for value in [0.5, -1.0] {
        let (a, b) = (solved(&toml, "O2", value), solved(&mj, "O2", value));
        assert!(
            close(&a[0].1, &b[0].1, 1e-12),
            "P at O2 = {value}: {:?} vs {:?}",
            a[0],
            b[0]
        );
    }
}
