//! The joints' reference screws and points from one evaluation of each joint's expressions.
//!
//! The rank decision needs both: the screws for the matrix, the points for its conditioning
//! (centre and length scale). [`Mechanism::joint_twists`] and [`Mechanism::joint_positions`]
//! each evaluate every joint's `at` (and build the params' name index), so asking for both
//! evaluates the points twice; on the 500-joint TSDAM ring that was a fifth of the sparse
//! rank decision. [`Mechanism::joint_twists_and_positions`] evaluates each once, with the same
//! arithmetic, so the results are bit for bit those of the two calls (checked below on every
//! graph).

use crate::error::KinematicsError;
use nalgebra::Vector3;
use screwkit_graph::Mechanism;
use screwkit_screw::Twist;

/// Every joint's unit screws (one per freedom) and its `at` point, world frame, reference
/// configuration.
pub struct ReferenceJoints {
    /// As [`Mechanism::joint_twists`].
    pub twists: Vec<Vec<Twist<f64>>>,
    /// As [`Mechanism::joint_positions`].
    pub points: Vec<Vector3<f64>>,
}

impl ReferenceJoints {
    /// Evaluate `m`'s joints at its params' values.
    pub fn evaluate(m: &Mechanism) -> Result<Self, KinematicsError> {
        let (twists, points) = m.joint_twists_and_positions::<f64>(&m.param_values_f64())?;
        Ok(Self { twists, points })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use screwkit_test_support::{graph_files, load_graph};

    /// Bit for bit the graph crate's two evaluations, on every graph in `graphs/` and on the
    /// ring at a medium size (the one the rank decision is timed on).
    #[test]
    fn one_evaluation_equals_the_graph_crates_two_calls() {
        let mut mechanisms: Vec<(String, Mechanism)> = graph_files()
            .into_iter()
            .map(|f| {
                let m = load_graph(&f, &[]);
                (f, m)
            })
            .collect();
        mechanisms.push((
            "ring 20".into(),
            load_graph("tsdam-ring.toml", &["units=20"]),
        ));
        for (what, m) in &mechanisms {
            let params = m.param_values_f64();
            let got = ReferenceJoints::evaluate(m).unwrap();
            let want_twists = m.joint_twists::<f64>(&params).unwrap();
            let want_points = m.joint_positions::<f64>(&params).unwrap();
            assert_eq!(got.points, want_points, "{what}");
            assert_eq!(got.twists.len(), want_twists.len(), "{what}");
            for (g, w) in got.twists.iter().zip(&want_twists) {
                let g: Vec<_> = g.iter().map(|t| t.to_vector()).collect();
                let w: Vec<_> = w.iter().map(|t| t.to_vector()).collect();
                assert_eq!(g, w, "{what}");
            }
        }
    }

    /// The rank decision's columns at the reference ([`crate::sparse_rank::reference_columns`],
    /// from one evaluation) are those of the solvers' loop evaluation at q = 0 (products of
    /// exponentials, logs and dexp⁻¹ that are all identities there), to roundoff.
    #[test]
    fn reference_columns_equal_the_loop_evaluation_at_zero() {
        for (file, params) in [
            ("tsdam-ring.toml", &["units=4"][..]),
            ("lazy-tongs.toml", &[]),
            ("bennett.toml", &[]),
            ("tsdam-ring-spherical.toml", &[]),
            ("slider-crank.toml", &[]),
            ("n-four-bar.toml", &["n=6"]),
        ] {
            let m = load_graph(file, params);
            let t = screwkit_graph::Topology::new(&m);
            let model = crate::model::KinematicModel::new(&m, &t).unwrap();
            let geo = crate::model::Geometry::new(&m, &m.param_values_f64()).unwrap();
            let want = crate::engine::evaluate(&model, &geo, &vec![0.0; model.freedom_count()]);
            let joints = ReferenceJoints::evaluate(&m).unwrap();
            let (center, scale) = crate::constraint::conditioning(&joints.points);
            let screws: Vec<_> = joints.twists.into_iter().flatten().collect();
            let loops = crate::model::loop_factors(&m, &t);
            let got = crate::sparse_rank::reference_columns(&loops, &screws, &center, scale);
            assert_eq!(got.len(), want.columns.len(), "{file}");
            for (g, w) in got.iter().zip(&want.columns) {
                for (a, b) in g.iter().zip(w) {
                    assert!(
                        (a - b).abs() <= 1e-14 * (1.0 + b.abs()),
                        "{file}: {g:?} {w:?}"
                    );
                }
            }
        }
    }
}
