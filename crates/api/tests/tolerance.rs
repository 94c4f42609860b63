//! `tolerance` against independent truths: the first-order covariance of the four-bar's
//! coupler point against the closed-form geometry differentiated in each link length (dual
//! numbers, test-support's `FourBar`, no screws); the Monte Carlo against the first order
//! within the sampling error; samples that do not depend on how the run is split; refusals.

use num_dual::Dual64;
use screwkit_api::load::{read_text, resolve};
use screwkit_api::tolerance::{Tolerance, sigma, statistics};
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::Kinematics;
use screwkit_test_support::{FourBar, graph_path};

fn four_bar() -> (Source, Mechanism) {
    let source = read_text(&graph_path("four-bar.toml"), "a graph file").unwrap();
    let m = resolve(&source, &[]).unwrap();
    (source, m)
}

/// The crank 90° past the reference; σ = 0.1 mm on each of a, b, c, d.
fn analysis(sigmas: &[&str]) -> Result<Tolerance, screwkit_api::Error> {
    let (source, m) = four_bar();
    let k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
    let sigmas = sigmas
        .iter()
        .map(|s| sigma(s))
        .collect::<Result<Vec<_>, _>>()?;
    Tolerance::new(
        &m,
        k,
        &[std::f64::consts::FRAC_PI_2],
        &sigmas,
        &["P".to_string()],
        &source,
    )
}

const LENGTHS: [&str; 4] = ["a=0.1mm", "b=0.1mm", "c=0.1mm", "d=0.1mm"];

/// ∂P/∂(a, b, c, d) of the open assembly at θ = 60° + 90°, each by its own dual seed.
fn closed_form_sensitivities() -> Vec<[f64; 2]> {
    let theta = FourBar::THETA0 + std::f64::consts::FRAC_PI_2;
    (0..4)
        .map(|k| {
            let mut fb = FourBar::GRAPH.lift::<Dual64>();
            let seed = |x: &mut Dual64| *x = Dual64::new(x.re, 1.0);
            match k {
                0 => seed(&mut fb.a),
                1 => seed(&mut fb.b),
                2 => seed(&mut fb.c),
                _ => seed(&mut fb.d),
            }
            let p = fb.pose(Dual64::from_re(theta)).p;
            [p[0].eps, p[1].eps]
        })
        .collect()
}

#[test]
fn first_order_covariance_is_the_closed_form_geometry_differentiated() {
    let t = analysis(&LENGTHS).unwrap();
    let s = closed_form_sensitivities();
    let sigma = 1e-4;
    let mut expected = [[0.0; 3]; 3];
    for d in &s {
        for i in 0..2 {
            for j in 0..2 {
                expected[i][j] += sigma * sigma * d[i] * d[j];
            }
        }
    }
    let got = t.points[0].covariance;
    let scale = expected[0][0].max(expected[1][1]);
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (got[i][j] - expected[i][j]).abs() <= 1e-9 * scale,
                "Σ[{i}][{j}]: {} against the closed form's {}",
                got[i][j],
                expected[i][j]
            );
        }
    }
    // Each param's one-σ displacement is σ times its closed-form derivative.
    for (c, d) in t.points[0].contributions.iter().zip(&s) {
        assert!((c[0] - sigma * d[0]).abs() <= 1e-9 * sigma * (d[0].abs() + d[1].abs()));
        assert!((c[1] - sigma * d[1]).abs() <= 1e-9 * sigma * (d[0].abs() + d[1].abs()));
    }
}

#[test]
fn monte_carlo_agrees_with_the_first_order_within_the_sampling_error() {
    let t = analysis(&LENGTHS).unwrap();
    let n = 4000u64;
    let results = t.samples(7, 0..n, 2);
    let mc = statistics(&t.point_ids(), &t.points, 7, &results);
    assert_eq!(mc.failed, 0, "{:?}", mc.failures);
    let first = &t.points[0];
    let sample = &mc.points[0];
    // A normal sample's standard deviation has relative standard error 1/√(2(n−1)); the
    // second-order bias at σ = 0.1 mm on 40–120 mm links is far below it. Four standard errors.
    let allowed = 4.0 / (2.0 * (n - 1) as f64).sqrt();
    for axis in 0..2 {
        let ratio = sample.std[axis] / first.std[axis];
        assert!(
            (ratio - 1.0).abs() < allowed,
            "axis {axis}: Monte Carlo std {} against first order {} (ratio {ratio}, allowed ±{allowed})",
            sample.std[axis],
            first.std[axis]
        );
        // The mean is the nominal position within four standard errors of a mean.
        let mean_error = (sample.mean[axis] - first.position[axis]).abs();
        assert!(mean_error < 4.0 * first.std[axis] / (n as f64).sqrt());
    }
    // A planar mechanism scatters in its plane only.
    assert!(sample.std[2] < 1e-12 && first.std[2] < 1e-12);
}

#[test]
fn samples_do_not_depend_on_the_split() {
    let t = analysis(&LENGTHS[..2]).unwrap();
    let whole = t.samples(3, 0..40, 1);
    let mut parts = t.samples(3, 0..17, 2);
    parts.extend(t.samples(3, 17..40, 3));
    assert_eq!(whole, parts);
    // Another seed draws other designs.
    assert_ne!(whole, t.samples(4, 0..40, 1));
}

#[test]
fn refusals_name_what_is_wrong() {
    let msg = |r: Result<Tolerance, screwkit_api::Error>| match r {
        Ok(_) => panic!("expected a refusal"),
        Err(e) => (e.is_input(), e.to_string()),
    };
    let (input, m) = msg(analysis(&["L2=0.1mm"]));
    assert!(input && m.contains("no param `L2`"), "{m}");
    let (input, m) = msg(analysis(&["a=0.1mm", "Ax=0.1mm"]));
    assert!(input && m.contains("`Ax` follows `a`"), "{m}");
    let (input, m) = msg(analysis(&["a=-1mm"]));
    assert!(input && m.contains("positive"), "{m}");
    let (input, m) = msg(analysis(&["a=0.1mm", "a=0.2mm"]));
    assert!(input && m.contains("twice"), "{m}");
}

#[test]
fn a_param_that_breaks_bennetts_condition_is_refused() {
    let source = read_text(&graph_path("bennett.toml"), "a graph file").unwrap();
    let m = resolve(&source, &[]).unwrap();
    let mut k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
    if k.inputs.is_empty() {
        k.set_inputs(&["J1".to_string()]).unwrap();
    }
    let targets = vec![0.1; k.inputs.len()];
    let r = Tolerance::new(&m, k, &targets, &[("b".to_string(), 1e-4)], &[], &source);
    match r {
        Ok(_) => panic!("b pinned breaks the Bennett condition: no first-order motion exists"),
        Err(e) => assert!(e.to_string().contains("does not exist"), "{e}"),
    }
}
