//! Parallelism is an option (`SolverOptions::par`, `StudyOptions::par`, the `par` of
//! `Mobility::at_reference`), never faer's process-wide setting.
//!
//! Two threads must give the same answers as one to roundoff: a parallel factorisation
//! reorders sums, so its results differ in the last digits and no more. And nothing in this
//! crate may read faer's global: a child process disables it (faer then panics on any read)
//! and runs every factorisation path.

use crate::dynamics::{state_at, with_masses};
use screwkit_graph::Topology;
use screwkit_kinematics::{
    DEFAULT_RANK_TOLERANCE, Engine, InverseDynamics, Kinematics, Mobility, Par, ReferenceStudy,
    StudyOptions,
};
use screwkit_test_support::{kinematics, load_graph};

/// Roundoff of solves and rank decisions on these small, well-conditioned mechanisms, relative
/// to the largest entry (singular values) or absolute in radians and length scales (joint
/// values): a reordered sum differs by a few ulps of the terms, far below this.
const AGREE: f64 = 1e-12;

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn on(k: &Kinematics, par: Par) -> Kinematics {
    let mut k = k.clone();
    k.options.par = par;
    k
}

#[test]
fn two_threads_agree_with_one() {
    let two = Par::rayon(2);
    // Mobility, dense and sparse: the Bennett linkage (rank 3 of 6: mobility 1 with three
    // redundant constraints, Bennett 1914) and a 12-unit TSDAM ring (the sparse iteration).
    for (file, params, sparse) in [
        ("bennett.toml", &[][..], false),
        ("tsdam-ring.toml", &["units=12"][..], true),
    ] {
        let m = load_graph(file, params);
        let t = Topology::new(&m);
        let mobility = |par| {
            if sparse {
                Mobility::sparse_at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, par).unwrap()
            } else {
                Mobility::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, par).unwrap()
            }
        };
        let (one, many) = (mobility(Par::Seq), mobility(two));
        assert_eq!(one.rank, many.rank, "{file}");
        assert_eq!(one.mobility, many.mobility, "{file}");
        if sparse {
            // The iteration converges the values the decision rests on (the dropped ones, at
            // roundoff, and the smallest kept one, to ~1e-10); the rest of its final block are
            // not converged (docs/mobility-json.md) and may differ with the summation order.
            let kept = |m: &Mobility| m.smallest_kept_sigma.unwrap();
            let d = (kept(&one) - kept(&many)).abs() / kept(&one);
            assert!(
                d <= 1e-8,
                "{file}: smallest kept σ differs by {d:e}, relatively"
            );
            for m in [&one, &many] {
                let dropped = m.largest_dropped_sigma.unwrap();
                assert!(dropped < 1e-12, "{file}: largest dropped σ {dropped:e}");
            }
        } else {
            let d = max_diff(&one.singular_values, &many.singular_values);
            assert!(d <= AGREE, "{file}: singular values differ by {d:e}");
        }
    }
    // Position, velocity and acceleration, dense and sparse engines.
    for (file, params, targets, engine) in [
        ("four-bar.toml", &[][..], &[0.7][..], Engine::Dense),
        ("bennett.toml", &[][..], &[0.4][..], Engine::Dense),
        (
            "tsdam-ring.toml",
            &["units=12"][..],
            &[0.3][..],
            Engine::Sparse,
        ),
    ] {
        let mut k = kinematics(file, params);
        k.engine = engine;
        let rates = vec![0.5; targets.len()];
        let accels = vec![-0.2; targets.len()];
        let solve = |k: &Kinematics| {
            k.position_and_motion(&k.reference(), targets, &rates, &accels)
                .unwrap()
        };
        let ((c1, s1), (c2, s2)) = (solve(&on(&k, Par::Seq)), solve(&on(&k, two)));
        for (what, a, b) in [
            ("q", &c1.q, &c2.q),
            ("qd", &s1.qd, &s2.qd),
            ("qdd", &s1.qdd, &s2.qdd),
        ] {
            let d = max_diff(a, b);
            assert!(d <= AGREE, "{file}: {what} differs by {d:e}");
        }
    }
}

/// Set by [`no_factorisation_reads_the_global_parallelism`] for its child process.
const CHILD: &str = "SCREWKIT_TEST_GLOBAL_PARALLELISM_DISABLED";

#[test]
fn no_factorisation_reads_the_global_parallelism() {
    // The global is process-wide and the tests of this binary run side by side, so the check
    // runs alone in a child: this binary again, filtered to the ignored test below (a faer
    // call that reads the global panics there).
    screwkit_test_support::run_ignored_test_alone(
        "parallelism::every_path_runs_with_the_global_disabled",
        CHILD,
    );
}

#[test]
#[ignore = "run in a child process by no_factorisation_reads_the_global_parallelism"]
fn every_path_runs_with_the_global_disabled() {
    if std::env::var_os(CHILD).is_none() {
        return;
    }
    // From here any read of faer's global parallelism panics.
    faer::disable_global_parallelism();
    // Mobility (dense SVD; sparse shift-invert with thin QR and Ritz values), self-stress.
    let m = load_graph("bennett.toml", &[]);
    let t = Topology::new(&m);
    let mob = Mobility::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, Par::Seq).unwrap();
    let c = screwkit_kinematics::ConstraintMatrix::reference(&m, &t).unwrap();
    screwkit_kinematics::SelfStress::from_matrix(&m, &t, &c, mob.rank, Par::Seq).unwrap();
    let ring = load_graph("tsdam-ring.toml", &["units=12"]);
    let rt = Topology::new(&ring);
    Mobility::sparse_at_reference(&ring, &rt, DEFAULT_RANK_TOLERANCE, Par::Seq).unwrap();
    // The reference study: mobility, the input sweep (dense continuation), its view.
    ReferenceStudy::compute(&m, &StudyOptions::default()).unwrap();
    // Dense and sparse solves, the singular analysis, sensitivities.
    let k = kinematics("bennett.toml", &[]);
    let (_, s) = k
        .position_and_motion(&k.reference(), &[0.4], &[0.5], &[-0.2])
        .unwrap();
    k.finite_mobility(&k.reference()).unwrap();
    let p = m.params.first().expect("bennett has params").name.clone();
    k.sensitivity(&m, &s, &p).unwrap();
    let mut sparse = kinematics("tsdam-ring.toml", &["units=12"]);
    sparse.engine = Engine::Sparse;
    sparse
        .position_and_motion(&sparse.reference(), &[0.3], &[0.05], &[0.01])
        .unwrap();
    // Joint reactions of an indeterminate linkage (the pivoted QR of the self-stress part).
    let mb = with_masses("bennett.toml");
    let kb = screwkit_test_support::kinematics_of(&mb);
    let inv = InverseDynamics::new(&mb).unwrap();
    let st = state_at(&kb, 0.6, 2.0, -3.0);
    let d = inv.at(&kb, &st).unwrap();
    inv.reactions(&kb, &st, &d).unwrap();
}
