//! Study results as trees: the numbers of the CLI's JSON and CSV, built from the same
//! library results (the CLI builds its own JSON; a later issue moves those builders into the
//! library, and these can then be derived from them).

use crate::tree::{Node, Value};
use screwkit_kinematics::{FiniteMobility, Kinematics, Mobility, MotionState};
use std::sync::Arc;

fn opt(x: Option<f64>, why: &str) -> Node {
    x.map_or_else(|| Node::Null(why.to_string()), Node::num)
}

/// The numbers of `screwkit mobility --json`, in its order.
pub fn mobility_tree(m: &Mobility, f: Option<&FiniteMobility>) -> Node {
    let not_analysed = "the finite mobility was not analysed: the mechanism is above the size the dense solver analyses";
    let b = |x: bool| if x { 1.0 } else { 0.0 };
    let mut v: Vec<(String, Node)> = vec![
        ("bodies".into(), Node::num(m.bodies as f64)),
        ("joints".into(), Node::num(m.joints as f64)),
        ("freedoms".into(), Node::num(m.freedoms as f64)),
        ("loops".into(), Node::num(m.loops as f64)),
        ("rank".into(), Node::num(m.rank as f64)),
        ("mobility".into(), Node::num(m.mobility as f64)),
        (
            "redundant_constraints".into(),
            Node::num(m.redundant_constraints as f64),
        ),
        (
            "gruebler_kutzbach".into(),
            Node::num(m.gruebler_kutzbach as f64),
        ),
        (
            "singular".into(),
            opt(f.map(|f| b(f.singular)), not_analysed),
        ),
        (
            "finite_mobility".into(),
            opt(f.map(|f| f.finite as f64), not_analysed),
        ),
        (
            "idle_freedoms".into(),
            opt(f.map(|f| f.idle_freedoms as f64), not_analysed),
        ),
        ("tolerance".into(), Node::num(m.tolerance)),
        (
            "smallest_kept_sigma".into(),
            opt(m.smallest_kept_sigma, "no singular value is kept (rank 0)"),
        ),
        (
            "largest_dropped_sigma".into(),
            opt(
                m.largest_dropped_sigma,
                "no singular value is dropped (full rank)",
            ),
        ),
        (
            "singular_values".into(),
            Node::Leaf(Value::List(m.singular_values.clone())),
        ),
        ("length_scale".into(), Node::num(m.length_scale)),
        (
            "branches".into(),
            opt(f.map(|f| f.branches as f64), not_analysed),
        ),
    ];
    let nearby = match f {
        Some(f) => opt(
            f.rank_nearby.map(|r| r as f64),
            "nothing moves through the configuration",
        ),
        None => Node::Null(not_analysed.to_string()),
    };
    v.push(("rank_nearby".into(), nearby));
    Node::Map(v)
}

fn v3(v: &impl std::ops::Index<usize, Output = f64>) -> Vec<f64> {
    vec![v[0], v[1], v[2]]
}

/// The numbers of `screwkit solve --json`.
pub fn solve_tree(
    k: &Kinematics,
    s: &MotionState,
    residual: f64,
    iterations: usize,
    steps: usize,
) -> Node {
    let m = &k.model;
    let map =
        |v: Vec<(&str, Node)>| Node::Map(v.into_iter().map(|(k, n)| (k.to_string(), n)).collect());
    let joints = Node::Map(
        m.freedoms
            .iter()
            .enumerate()
            .map(|(f, fr)| {
                (
                    fr.label.clone(),
                    map(vec![
                        ("q", Node::num(s.q[f])),
                        ("qd", Node::num(s.qd[f])),
                        ("qdd", Node::num(s.qdd[f])),
                    ]),
                )
            })
            .collect(),
    );
    let points = Node::Map(
        m.point_ids
            .iter()
            .enumerate()
            .map(|(i, id)| {
                let p = &s.points[i];
                (
                    id.clone(),
                    map(vec![
                        ("position", Node::vector(&v3(&p.position))),
                        ("velocity", Node::vector(&v3(&p.velocity))),
                        ("acceleration", Node::vector(&v3(&p.acceleration))),
                    ]),
                )
            })
            .collect(),
    );
    let bodies = Node::Map(
        m.body_names
            .iter()
            .enumerate()
            .map(|(b, name)| {
                let bm = &s.bodies[b];
                let r = &bm.pose.rotation;
                let rows = (0..3)
                    .map(|i| {
                        (
                            i.to_string(),
                            Node::vector(&[r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
                        )
                    })
                    .collect();
                (
                    name.clone(),
                    map(vec![
                        ("rotation", Node::Map(rows)),
                        ("translation", Node::vector(&v3(&bm.pose.translation))),
                        ("angular_velocity", Node::vector(&v3(&bm.twist.w))),
                        (
                            "angular_acceleration",
                            Node::vector(&v3(&bm.acceleration.w)),
                        ),
                    ]),
                )
            })
            .collect(),
    );
    map(vec![
        ("converged", Node::num(1.0)),
        ("residual", Node::num(residual)),
        ("iterations", Node::num(iterations as f64)),
        ("steps", Node::num(steps as f64)),
        ("idle_freedoms", Node::num(s.info.idle as f64)),
        ("joints", joints),
        ("points", points),
        ("bodies", bodies),
    ])
}

/// The columns of `screwkit simulate`'s CSV as series: `t`, each joint's q, qd, qdd, each
/// point's position, velocity, acceleration.
pub fn simulate_tree(k: &Kinematics, t: Arc<[f64]>, states: &[&MotionState]) -> Node {
    let m = &k.model;
    let series = |f: &dyn Fn(&MotionState) -> Value| {
        Node::Leaf(Value::Series {
            t: t.clone(),
            items: states.iter().map(|s| f(s)).collect(),
        })
    };
    let map =
        |v: Vec<(&str, Node)>| Node::Map(v.into_iter().map(|(k, n)| (k.to_string(), n)).collect());
    let joints = Node::Map(
        m.freedoms
            .iter()
            .enumerate()
            .map(|(f, fr)| {
                (
                    fr.label.clone(),
                    map(vec![
                        ("q", series(&|s| Value::Num(s.q[f]))),
                        ("qd", series(&|s| Value::Num(s.qd[f]))),
                        ("qdd", series(&|s| Value::Num(s.qdd[f]))),
                    ]),
                )
            })
            .collect(),
    );
    let points = Node::Map(
        m.point_ids
            .iter()
            .enumerate()
            .map(|(i, id)| {
                (
                    id.clone(),
                    map(vec![
                        (
                            "position",
                            series(&|s| Value::Vector(v3(&s.points[i].position))),
                        ),
                        (
                            "velocity",
                            series(&|s| Value::Vector(v3(&s.points[i].velocity))),
                        ),
                        (
                            "acceleration",
                            series(&|s| Value::Vector(v3(&s.points[i].acceleration))),
                        ),
                    ]),
                )
            })
            .collect(),
    );
    map(vec![
        (
            "t",
            Node::Leaf(Value::Series {
                t: t.clone(),
                items: t.iter().map(|x| Value::Num(*x)).collect(),
            }),
        ),
        ("joints", joints),
        ("points", points),
    ])
}
