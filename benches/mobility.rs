//! Mobility of large closed-loop mechanisms: how long the two stages take.
//!
//! - `load_topology`: parse the graph file, resolve params and expand the repeated module
//!   (`screwkit_graph::load`), then build the multigraph, spanning tree and cycle basis
//!   (`Topology::new`).
//! - `mobility`: `Mobility::at_reference` on the loaded mechanism — evaluate the joint screws,
//!   assemble the dense 6·loops × freedoms loop-closure matrix, and take its SVD for the rank.
//!
//! Mechanisms: the planar lazy tongs of `graphs/lazy-tongs.toml` with n = 10, 50, 200 cells
//! (n loops, 3n + 1 joints), and a generated spherical scissor chain of the same topology whose
//! revolute axes all pass through one point in generic, non-parallel directions (each loop a
//! spherical 4R; mobility 1 by the spherical Grübler count 3(2n + 1) − 2(3n + 1) = 1).
//!
//! Run: `cargo bench --bench mobility` (see `benches/README.md` for results).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility, Par};
use std::hint::black_box;
use std::time::Duration;

/// The spherical scissor chain: the lazy tongs' topology (frame, slider, n cells of two bars
/// joined at a centre pin, cell k's bar ends pinned to cell k + 1), every axis through the
/// origin. Copy k is copy 1 rotated by (k − 1)·17° about a tilted axis, so every loop is the
/// same generic spherical 4R turned in space.
const SPHERICAL_CHAIN: &str = r#"
name = "spherical scissor chain (generated)"
ground = "frame"

[params]
n = 10

[[joint]]
id = "O"
kind = "revolute"
bodies = ["frame", "a#1"]
at = [0, 0, 0]
axis = [0.6, 0.0, 0.8]

[[joint]]
id = "Q"
kind = "revolute"
bodies = ["b#1", "slider"]
at = [0, 0, 0]
axis = [0.0, 0.6, 0.8]

[[joint]]
id = "S"
kind = "revolute"
bodies = ["frame", "slider"]
at = [0, 0, 0]
axis = [-0.5, 0.5, 0.7]

[[module]]
id = "cell"
count = "n"
cyclic = false
shared = []
rotate_axis = [0.2, 0.3, 1.0]
rotate_angle = "(k-1)*17deg"
rotate_at = [0, 0, 0]

[[module.joint]]
id = "C"
kind = "revolute"
bodies = ["a", "b"]
at = [0, 0, 0]
axis = [0.3, -0.2, 0.9]

[[module.link]]
id = "T"
kind = "revolute"
bodies = ["a", "next:b"]
at = [0, 0, 0]
axis = [0.7, 0.4, 0.5]

[[module.link]]
id = "L"
kind = "revolute"
bodies = ["b", "next:a"]
at = [0, 0, 0]
axis = [-0.4, 0.8, 0.45]
"#;

/// One benchmarked mechanism: a graph file and the `n` it is loaded with.
struct Case {
    label: &'static str,
    source: Source,
    overrides: Vec<ParamOverride>,
    n: usize,
}

fn lazy_tongs_text() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/graphs/lazy-tongs.toml");
    std::fs::read_to_string(path).expect("graphs/lazy-tongs.toml exists")
}

fn cases() -> Vec<Case> {
    let tongs = Source::new("graphs/lazy-tongs.toml", lazy_tongs_text());
    let sphere = Source::new("spherical-chain.toml", SPHERICAL_CHAIN);
    let mut cases = Vec::new();
    for n in [10, 50, 200] {
        cases.push(Case {
            label: "lazy-tongs",
            source: tongs.clone(),
            overrides: vec![ParamOverride::parse(&format!("n={n}")).expect("n=N parses")],
            n,
        });
    }
    cases.push(Case {
        label: "spherical-chain",
        source: sphere,
        overrides: vec![ParamOverride::parse("n=200").expect("n=N parses")],
        n: 200,
    });
    cases
}

fn load_case(c: &Case) -> (Mechanism, Topology) {
    let m = load(&c.source, &c.overrides).expect("the benchmark graph loads");
    let t = Topology::new(&m);
    (m, t)
}

/// Check the answer once, and print the sizes that go into the README table.
fn describe(c: &Case) {
    let (m, t) = load_case(c);
    let mob =
        Mobility::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, Par::rayon(0)).expect("mobility");
    assert_eq!(mob.loops, c.n, "{}: one loop per cell", c.label);
    assert_eq!(mob.mobility, 1, "{} n={}: mobility 1", c.label, c.n);
    eprintln!(
        "{} n={}: bodies {}, joints {}, freedoms {}, loops {}, matrix {}x{}, rank {}, \
         mobility {}, smallest kept sigma {:.3e}",
        c.label,
        c.n,
        mob.bodies,
        mob.joints,
        mob.freedoms,
        mob.loops,
        6 * mob.loops,
        mob.freedoms,
        mob.rank,
        mob.mobility,
        mob.smallest_kept_sigma.unwrap_or(f64::NAN),
    );
}

/// Small cases get many samples; the 200-loop ones few (criterion's minimum is 10).
fn sample_size(n: usize) -> usize {
    if n >= 200 { 10 } else { 30 }
}

fn bench_load_topology(c: &mut Criterion) {
    let mut group = c.benchmark_group("load_topology");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for case in cases() {
        describe(&case);
        group.sample_size(sample_size(case.n));
        group.bench_with_input(BenchmarkId::new(case.label, case.n), &case, |b, case| {
            b.iter(|| {
                let m = load(black_box(&case.source), black_box(&case.overrides)).unwrap();
                let t = Topology::new(&m);
                black_box((m, t))
            })
        });
    }
    group.finish();
}

fn bench_mobility(c: &mut Criterion) {
    let mut group = c.benchmark_group("mobility");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for case in cases() {
        let (m, t) = load_case(&case);
        group.sample_size(sample_size(case.n));
        group.bench_with_input(
            BenchmarkId::new(case.label, case.n),
            &(m, t),
            |b, (m, t)| {
                b.iter(|| {
                    Mobility::at_reference(
                        black_box(m),
                        black_box(t),
                        DEFAULT_RANK_TOLERANCE,
                        Par::rayon(0),
                    )
                    .unwrap()
                })
            },
        );
    }
    group.finish();
}

/// The finite-mobility analysis at a singular configuration: the A02 N-four-bar laid flat
/// (`graphs/n-four-bar.toml --param theta=0`), N = 2, 4, 6 (its cost against N is in
/// docs/testing.md).
fn bench_finite_mobility(c: &mut Criterion) {
    let mut group = c.benchmark_group("finite_mobility_a02_flat");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5))
        .sample_size(10);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/graphs/n-four-bar.toml");
    let text = std::fs::read_to_string(path).unwrap();
    for n in [2usize, 4, 6] {
        let overrides = [format!("n={n}"), "theta=0".to_string()]
            .iter()
            .map(|o| ParamOverride::parse(o).unwrap())
            .collect::<Vec<_>>();
        let m = load(&Source::new("n-four-bar.toml", text.clone()), &overrides).unwrap();
        let t = Topology::new(&m);
        let mut k = screwkit_kinematics::Kinematics::new(&m, &t).unwrap();
        k.options.par = Par::rayon(0);
        let q = k.reference();
        group.bench_with_input(BenchmarkId::new("n", n), &(k, q), |b, (k, q)| {
            b.iter(|| black_box(k.finite_mobility(black_box(q)).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    bench_load_topology,
    bench_mobility,
    bench_finite_mobility
);
criterion_main!(benches);
