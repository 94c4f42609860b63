//! The frame analysis of `screwkit structure` on the latched TSDAM ring
//! (`graphs/tsdam-ring-latched.toml`, every pin latched, aluminium tubes 50 × 2 mm).
//!
//! Groups:
//! - `structure-ring24`: the 24-unit ring (600 joints) at 8 elements a member (4,944 nodes,
//!   4,608 elements, 27,936 free freedoms), held at `hubB#1` as the file says: `static` (both
//!   load cases on one factorisation, [`solve_static`]), `modes10` (the 10 lowest modes,
//!   [`modal`]) and `analyse` (both, with the equilibrium-matrix attempt: what the command
//!   computes after the configuration, [`analyse`]); the model is built outside the loop
//!   (`build` times that: body poses, nodes, elements, links);
//! - `structure-ring2000`: the 2,000-unit ring (50,000 joints) at the file's 4 elements a
//!   member, resting on every bottom hub (`Q2_L9#k` held in all six freedoms, as the study in
//!   `crates/deployable` does: held at one corner a ring of 2,000 planar units sags by the
//!   square of its circumference, and its stiffness is singular to working precision) —
//!   `static` only, 10 samples.
//!
//! Run: `cargo bench --bench structure` (about 3 minutes on 2 cores), or one group, e.g.
//! `cargo bench --bench structure -- structure-ring24`. The command itself (with the
//! configuration solve and the process) is timed by `benches/peers/run --structure-only`.

use criterion::{Criterion, criterion_group, criterion_main};
use screwkit_graph::{Mechanism, ParamOverride, Source, StructureSpec, Topology, load};
use screwkit_kinematics::Kinematics;
use screwkit_structure::from_mechanism::{MechanismStructure, build};
use screwkit_structure::{ModalOptions, analyse, modal, solve_static};
use std::hint::black_box;
use std::time::Duration;

fn ring(units: usize) -> (Mechanism, Kinematics, Vec<f64>) {
    let path = format!(
        "{}/graphs/tsdam-ring-latched.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("graph file");
    let over = ParamOverride::parse(&format!("units={units}")).expect("param");
    let m = load(&Source::new("tsdam-ring-latched.toml", text), &[over]).expect("loads");
    let mut k = Kinematics::new(&m, &Topology::new(&m)).expect("model");
    // faer's default, as the structure's own factorisations use (the CLI passes one thread).
    k.options.par = screwkit_kinematics::Par::rayon(0);
    let q = k.reference();
    (m, k, q)
}

/// The file's structure with `elements` a member and, if `on_hubs`, every bottom hub held.
fn spec(m: &Mechanism, elements: usize, on_hubs: bool) -> StructureSpec {
    let mut s = m.structure.clone().expect("[structure]");
    s.elements = elements;
    if on_hubs {
        s = screwkit_deployable::structure_study::on_bottom_hubs(m, &s, 1);
    }
    s
}

fn structure(m: &Mechanism, k: &Kinematics, q: &[f64], s: &StructureSpec) -> MechanismStructure {
    build(m, k, q, s).expect("structure")
}

fn bench_ring24(c: &mut Criterion) {
    let (m, k, q) = ring(24);
    let s = spec(&m, 8, false);
    let st = structure(&m, &k, &q, &s);
    let mut g = c.benchmark_group("structure-ring24");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("build", |b| b.iter(|| black_box(structure(&m, &k, &q, &s))));
    g.bench_function("static", |b| {
        b.iter(|| black_box(solve_static(&st.model).expect("static")))
    });
    let options = ModalOptions {
        modes: 10,
        ..ModalOptions::default()
    };
    g.bench_function("modes10", |b| {
        b.iter(|| black_box(modal(&st.model, &options).expect("modes")))
    });
    g.bench_function("analyse", |b| {
        b.iter(|| black_box(analyse(&st, 10).expect("analysis")))
    });
    g.finish();
}

fn bench_ring2000(c: &mut Criterion) {
    let (m, k, q) = ring(2000);
    let s = spec(&m, 4, true);
    let st = structure(&m, &k, &q, &s);
    let mut g = c.benchmark_group("structure-ring2000");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(20));
    g.bench_function("static", |b| {
        b.iter(|| black_box(solve_static(&st.model).expect("static")))
    });
    g.finish();
}

criterion_group!(benches, bench_ring24, bench_ring2000);
criterion_main!(benches);
