//! Study results: every path a claim may name is in the shape known before the run, and the
//! values at the paths are the library's own results (position and motion solved here directly
//! through `Kinematics`, the rank through `Mobility`), not a re-derivation.

use screwkit_graph::{Source, Topology};
use screwkit_test_support::graph_path;
use screwkit_validate::paper;
use screwkit_validate::study::{prepare, run, shape};
use screwkit_validate::tree::{Node, Value, get, resolve};

fn studies(
    rest: &str,
) -> Vec<(
    screwkit_validate::study::Study,
    Node,
    screwkit_validate::tree::Shape,
)> {
    let g = graph_path("four-bar.toml").display().to_string();
    let b = graph_path("bennett.toml").display().to_string();
    let text = format!(
        "[paper]\ntitle = \"t\"\ncitation = \"c\"\n\n\
         [[study]]\nid = \"fb\"\ngraph = '{g}'\ntask = \"solve\"\nset = {{ O2 = \"30 deg\" }}\nrate = {{ O2 = 2 }}\naccel = {{ O2 = -1 }}\n\n\
         [[study]]\nid = \"sim\"\ngraph = '{g}'\ntask = \"simulate\"\ninput = \"O2\"\nto = \"20 deg\"\nduration = 2\nsteps = 5\n\n\
         [[study]]\nid = \"mob\"\ngraph = '{b}'\ntask = \"mobility\"\n{rest}"
    );
    let p = paper::parse(&text, std::path::Path::new("/")).expect("parses");
    p.studies
        .into_iter()
        .map(|s| {
            let name = s.graph.display().to_string();
            let source = Source::new(name, std::fs::read_to_string(&s.graph).unwrap());
            let m = screwkit_graph::load(&source, &[]).unwrap();
            let prepared = prepare(&s, source, m).unwrap_or_else(|e| panic!("{e:?}"));
            let node = run(&s, &prepared).unwrap_or_else(|e| panic!("{e:?}"));
            let sh = shape(&s, &prepared);
            (s, node, sh)
        })
        .collect()
}

fn at(node: &Node, shape: &screwkit_validate::tree::Shape, path: &str) -> Value {
    let segs: Vec<&str> = path.split('.').collect();
    let (steps, _) = resolve(shape, &segs).unwrap_or_else(|e| panic!("{path}: {e:?}"));
    get(node, &steps).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn num(v: Value) -> f64 {
    match v {
        Value::Num(x) => x,
        other => panic!("not a number: {other:?}"),
    }
}

#[test]
fn the_shape_known_before_the_run_is_the_results_shape() {
    for (s, node, sh) in studies("") {
        assert_eq!(node.shape(&s.id), sh, "study {}", s.id);
    }
}

#[test]
fn solve_paths_hold_the_librarys_position_and_motion() {
    let all = studies("");
    let (_, node, sh) = &all[0];
    let m = screwkit_test_support::load_graph("four-bar.toml", &[]);
    let k = screwkit_test_support::kinematics_of(&m);
    let config = k.position(&k.reference(), &[30f64.to_radians()]).unwrap();
    let st = k.motion(&config.q, &[2.0], &[-1.0]).unwrap();
    let f = |label: &str| k.freedom(label).unwrap();
    assert_eq!(num(at(node, sh, "joints.O2.q")), 30f64.to_radians());
    assert_eq!(num(at(node, sh, "joints.A.q")), st.q[f("A")]);
    assert_eq!(num(at(node, sh, "joints.B.qd")), st.qd[f("B")]);
    assert_eq!(num(at(node, sh, "joints.O4.qdd")), st.qdd[f("O4")]);
    let p = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    assert_eq!(
        num(at(node, sh, "points.P.position.0")),
        st.points[p].position.x
    );
    assert_eq!(
        num(at(node, sh, "points.P.velocity.1")),
        st.points[p].velocity.y
    );
    assert_eq!(
        num(at(node, sh, "points.P.acceleration.2")),
        st.points[p].acceleration.z
    );
    let c = k
        .model
        .body_names
        .iter()
        .position(|b| b == "coupler")
        .unwrap();
    let body = &st.bodies[c];
    assert_eq!(
        num(at(node, sh, "bodies.coupler.rotation.0.1")),
        body.pose.rotation[(0, 1)]
    );
    assert_eq!(
        num(at(node, sh, "bodies.coupler.angular_velocity.2")),
        body.twist.w.z
    );
    assert_eq!(num(at(node, sh, "converged")), 1.0);
}

#[test]
fn simulate_paths_are_series_at_the_sample_times() {
    let all = studies("");
    let (_, node, sh) = &all[1];
    let Value::Series { t, items } = at(node, sh, "t") else {
        panic!("t is a series")
    };
    // 5 steps over 2 s: t = 0, 0.4, …, 2.
    assert_eq!(t.len(), 6);
    assert_eq!(items.len(), 6);
    for (k, x) in t.iter().enumerate() {
        assert!((x - 0.4 * k as f64).abs() < 1e-15, "{k}: {x}");
    }
    // The driven joint ends at 20 deg (quintic: at rest at both ends).
    let Value::Series { items: q, .. } = at(node, sh, "joints.O2.q") else {
        panic!()
    };
    assert!((num(q[5].clone()) - 20f64.to_radians()).abs() < 1e-12);
    let Value::Series { items: qd, .. } = at(node, sh, "joints.O2.qd") else {
        panic!()
    };
    assert_eq!(num(qd[0].clone()), 0.0);
    let Value::Series { items: v, .. } = at(node, sh, "points.P.velocity") else {
        panic!()
    };
    assert!(matches!(&v[2], Value::Vector(c) if c.len() == 3));
}

#[test]
fn mobility_paths_are_the_rank_decisions() {
    let all = studies("");
    let (_, node, sh) = &all[2];
    let m = screwkit_test_support::load_graph("bennett.toml", &[]);
    let mob = screwkit_kinematics::Mobility::at_reference(
        &m,
        &Topology::new(&m),
        1e-9,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap();
    assert_eq!(num(at(node, sh, "mobility")), mob.mobility as f64);
    assert_eq!(num(at(node, sh, "rank")), mob.rank as f64);
    assert_eq!(num(at(node, sh, "gruebler_kutzbach")), -2.0);
    assert_eq!(
        num(at(node, sh, "singular_values.0")),
        mob.singular_values[0]
    );
    // Bennett 1903: a finite one-parameter motion, on one branch.
    assert_eq!(num(at(node, sh, "finite_mobility")), 1.0);
    assert_eq!(num(at(node, sh, "branches")), 1.0);
}
