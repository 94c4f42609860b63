//! The screws `screwkit loops` prints are the screws the numerics use: the symbolic
//! coordinates (expression trees, cross products built symbolically) evaluated at the file's
//! params equal the numeric unit screws (`Twist::revolute` etc.) of every example graph.

use screwkit_graph::JointId;
use screwkit_graph::equations::joint_screws;
use screwkit_test_support::{graph_files, load_graph};

#[test]
fn symbolic_screws_evaluate_to_the_numeric_ones() {
    let mut checked = 0;
    for name in graph_files() {
        let m = load_graph(&name, &[]);
        let values = m.param_values_f64();
        let numeric = m.joint_twists::<f64>(&values).unwrap();
        let lookup = |v: &str| m.params.iter().position(|p| p.name == v).map(|i| values[i]);
        for (j, twists) in numeric.iter().enumerate() {
            for (f, s) in joint_screws(&m, JointId::new(j)).iter().enumerate() {
                let t = twists[f].to_vector();
                for (i, e) in s.iter().enumerate() {
                    let x = e.eval::<f64>(&lookup).unwrap();
                    assert!(
                        (x - t[i]).abs() <= 1e-12 * (1.0 + t[i].abs()),
                        "{name} {} freedom {f} coord {i}: {x} vs {}",
                        m.joints[j].id,
                        t[i]
                    );
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 12, "only {checked} graphs found");
}
