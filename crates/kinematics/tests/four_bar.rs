//! The planar four-bar against its closed form: coupler point position from the intersection
//! of two circles (Norton, "Design of Machinery", ch. 4), differentiated exactly in time with
//! num-dual along θ(t) — no screws, no loop equations. The solver drives the crank from the
//! reference (60°) far around, past 180° of travel. The closed form is written once, in
//! `screwkit_test_support::FourBar`. `four-bar-welded.toml` is the same linkage with its coupler
//! made of two bodies joined by a `fixed` joint (a weld): the same closed form must hold.

use screwkit_graph::Topology;
use screwkit_kinematics::DEFAULT_RANK_TOLERANCE;
use screwkit_kinematics::mobility::Mobility;
use screwkit_test_support::{FourBar, kinematics, load_graph};

#[test]
fn coupler_point_matches_the_closed_form_far_from_the_reference() {
    coupler_point_against_the_closed_form("four-bar.toml");
}

#[test]
fn a_welded_coupler_moves_as_one_body() {
    coupler_point_against_the_closed_form("four-bar-welded.toml");
}

#[test]
fn a_weld_adds_no_freedom_and_keeps_the_counts() {
    // Hand count: 4 revolute freedoms; the one loop's screws span the planar 3-system (rank 3),
    // so mobility 4 - 3 = 1 and 6 - 3 = 3 redundant constraints, with or without the weld.
    for graph in ["four-bar.toml", "four-bar-welded.toml"] {
        let m = load_graph(graph, &[]);
        assert_eq!(m.freedoms(), 4, "{graph}");
        let t = Topology::new(&m);
        // Both rank paths: the dense SVD and the sparse shift-invert iteration.
        for mob in [
            Mobility::at_reference(
                &m,
                &t,
                DEFAULT_RANK_TOLERANCE,
                screwkit_kinematics::Par::Seq,
            )
            .unwrap(),
            Mobility::sparse_at_reference(
                &m,
                &t,
                DEFAULT_RANK_TOLERANCE,
                screwkit_kinematics::Par::Seq,
            )
            .unwrap(),
        ] {
            assert_eq!(
                (mob.mobility, mob.rank, mob.redundant_constraints),
                (1, 3, 3),
                "{graph}"
            );
        }
    }
}

fn coupler_point_against_the_closed_form(graph: &str) {
    let k = kinematics(graph, &[]);
    let crank = k.freedom("O2").unwrap();
    let p = k.model.point_ids.iter().position(|id| id == "P").unwrap();
    let (rate, accel) = (1.3, -0.7);
    let mut q = k.reference();
    for deg in [30.0, 95.0, 181.0, 250.0, 300.0] {
        let target = f64::to_radians(deg);
        let c = k.position(&q, &[target]).unwrap();
        assert!(c.residual < 1e-12, "residual {}", c.residual);
        q = c.q;
        let s = k.motion(&q, &[rate], &[accel]).unwrap();
        let truth = FourBar::GRAPH
            .along(FourBar::THETA0 + target, rate, accel)
            .p;
        assert_eq!(s.q[crank], target, "the input is held exactly");
        assert_eq!((s.qd[crank], s.qdd[crank]), (rate, accel));
        let got = &s.points[p];
        for (i, truth) in truth.iter().enumerate() {
            let scale = |x: f64| x.abs().max(1e-3);
            assert!(
                (got.position[i] - truth.re).abs() <= 1e-9 * scale(truth.re),
                "x at {deg}°: {} vs {}",
                got.position[i],
                truth.re
            );
            assert!(
                (got.velocity[i] - truth.v1).abs() <= 1e-9 * scale(truth.v1),
                "v at {deg}°: {} vs {}",
                got.velocity[i],
                truth.v1
            );
            assert!(
                (got.acceleration[i] - truth.v2).abs() <= 1e-9 * scale(truth.v2),
                "a at {deg}°: {} vs {}",
                got.acceleration[i],
                truth.v2
            );
        }
        assert!(got.position[2].abs() < 1e-15 && got.velocity[2].abs() < 1e-15);
    }
}

#[test]
fn newton_returns_at_every_iteration_budget() {
    // Regression: a residual first within tolerance on the very last allowed iteration used to
    // fall through to `unreachable!`. Loose tolerances make the first residual within tolerance
    // a large one (above the 1e-15 that ends the polish early), so for some budget it is
    // reached exactly on the last iteration.
    use screwkit_kinematics::newton;
    use screwkit_kinematics::{Failure, SolverOptions};
    let k = kinematics("four-bar.toml", &[]);
    let passive: Vec<usize> = (1..k.model.freedom_count()).collect();
    let mut start = k.reference();
    start[0] = 0.3;
    let budgets = 0..8;
    let mut converged_on_last = 0;
    let mut converged = 0;
    for tolerance in [1e-2, 1e-3, 1e-4, 1e-6, 1e-8] {
        let mut first_converged = None;
        for max_iterations in budgets.clone() {
            let opts = SolverOptions {
                tolerance,
                max_iterations,
                ..SolverOptions::default()
            };
            // Converged, or out of budget (the one failure a regular start can have): never a
            // panic, and never another failure.
            match newton(&k.model, &k.geometry, start.clone(), &passive, &opts) {
                Ok((_, its)) => {
                    assert!(its <= max_iterations, "{its} > {max_iterations}");
                    converged_on_last += usize::from(its == max_iterations);
                    converged += 1;
                    first_converged.get_or_insert(max_iterations);
                }
                Err((_, Failure::IterationLimit { iterations, .. })) => {
                    assert_eq!(iterations, max_iterations, "tolerance {tolerance:e}");
                    // A larger budget never loses convergence.
                    assert!(
                        first_converged.is_none(),
                        "tolerance {tolerance:e}: converged with {first_converged:?} \
                         iterations but not with {max_iterations}"
                    );
                }
                Err((_, other)) => panic!("tolerance {tolerance:e}, {max_iterations}: {other}"),
            }
        }
        // Newton converges quadratically from 0.3 rad off: 7 iterations reach every one of
        // these tolerances, so each sweep must converge at least at its largest budget.
        assert!(
            first_converged.is_some(),
            "tolerance {tolerance:e}: no budget up to {} converged",
            budgets.end - 1
        );
    }
    // The floor: every tolerance converges within the largest budget and monotonically after
    // its first success, so at least one case per tolerance; the last-iteration case must be
    // among them.
    assert!(converged >= 5, "only {converged} converged cases");
    assert!(
        converged_on_last > 0,
        "the sweep must exercise the last-iteration case"
    );
}
