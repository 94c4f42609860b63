//! The one-pass evaluation of a mechanism's joints and points ([`SharedEval`] behind
//! `Mechanism::joint_twists`, `joint_positions`, `point_positions` and
//! `joint_twists_and_positions`) against evaluating every expression on its own, on every
//! graph in `graphs/` and on the TSDAM ring expanded to 20 units, in `f64` and in dual numbers
//! (the derivatives flow through the memo too).

use num_dual::Dual64;
use screwkit_graph::Mechanism;
use screwkit_graph::expr::{Expr, SharedEval};
use screwkit_screw::Scalar;
use screwkit_test_support::{graph_files, load_graph};
use std::collections::HashMap;

fn mechanisms() -> Vec<(String, Mechanism)> {
    let mut all: Vec<(String, Mechanism)> = graph_files()
        .into_iter()
        .map(|f| {
            let m = load_graph(&f, &[]);
            (f, m)
        })
        .collect();
    all.push((
        "ring 20".into(),
        load_graph("tsdam-ring.toml", &["units=20"]),
    ));
    all
}

fn param_index(m: &Mechanism) -> HashMap<&str, usize> {
    m.params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect()
}

/// Every expression of a joint or point, in the order the mechanism's passes evaluate them.
fn expressions(m: &Mechanism) -> Vec<&Expr> {
    let mut out = Vec::new();
    for j in &m.joints {
        out.extend(j.at.iter());
        out.extend(j.axis.iter().flatten());
        out.extend(j.axes.iter().flatten().flatten());
        out.extend(j.pitch.iter());
    }
    for p in &m.points {
        out.extend(p.at.iter());
    }
    out
}

fn agree<T: Scalar>(what: &str, m: &Mechanism, params: &[T], bits: impl Fn(&T) -> Vec<u64>) {
    let index = param_index(m);
    let vars = |name: &str| index.get(name).map(|&i| params[i]);
    let mut shared = SharedEval::new(&vars);
    let mut count = 0;
    for e in expressions(m) {
        let want = e.eval(&vars).map(|v| bits(&v));
        let got = shared.eval(e).map(|v| bits(&v));
        assert_eq!(got, want, "{what}: `{e}`");
        count += 1;
    }
    assert!(count > 0, "{what}: no expressions");
}

#[test]
fn one_pass_equals_each_expression_on_its_own() {
    for (what, m) in &mechanisms() {
        agree(what, m, &m.param_values_f64(), |v| vec![v.to_bits()]);
        // Every param a leaf with derivative 1: every value carries a derivative part.
        let duals = m
            .param_values::<Dual64>(&|p| Some(Dual64::new(p.value, 1.0)))
            .unwrap();
        agree(what, m, &duals, |v| vec![v.re.to_bits(), v.eps.to_bits()]);
    }
}

/// The mechanism's passes give what evaluating each joint's and point's `at` alone gives (the
/// screws built from them are checked against closed forms elsewhere).
#[test]
fn the_mechanism_passes_use_the_same_values() {
    for (what, m) in &mechanisms() {
        let params = m.param_values_f64();
        let index = param_index(m);
        let vars = |name: &str| index.get(name).map(|&i| params[i]);
        let joints = m.joint_positions::<f64>(&params).unwrap();
        let points = m.point_positions::<f64>(&params).unwrap();
        let wanted = m
            .joints
            .iter()
            .map(|j| (&j.id, &j.at))
            .chain(m.points.iter().map(|p| (&p.id, &p.at)));
        for (got, (id, at)) in joints.iter().chain(&points).zip(wanted) {
            for (k, e) in at.iter().enumerate() {
                let want = e.eval(&vars).unwrap();
                assert_eq!(got[k].to_bits(), want.to_bits(), "{what}: {id}");
            }
        }
    }
}
