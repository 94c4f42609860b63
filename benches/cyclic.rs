//! The cyclic rank decision of the TSDAM ring against the general path (issue 15, item 3).
//!
//! - `cyclic`: `screwkit_graph::load_cyclic` (copy 1 and the symmetry check, no expansion),
//!   then `cyclic_mobility` (⌊N/2⌋ + 1 complex SVDs of the ring's Fourier blocks), at
//!   units = 20, 400, 4000 and 40000 (1 000 000 joints).
//! - `general`: `screwkit_graph::load` (the full expansion), `Topology::new` and
//!   `Mobility::at_reference` (dense SVD at 20 units, sparse shift-invert at 400), beside it.
//!
//! Every case is checked once before it is timed (mobility 1, a trusted decision, and at 20 and
//! 400 units the same rank both ways). Run: `cargo bench --bench cyclic`; results in
//! benches/README.md.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use screwkit_graph::{CyclicLoad, ParamOverride, Source, Topology, load, load_cyclic};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility, Par, cyclic_mobility};
use std::hint::black_box;
use std::time::Duration;

fn ring_source() -> Source {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/graphs/tsdam-ring.toml");
    let text = std::fs::read_to_string(path).expect("graphs/tsdam-ring.toml exists");
    Source::new("graphs/tsdam-ring.toml", text)
}

fn units(n: usize) -> Vec<ParamOverride> {
    vec![ParamOverride::parse(&format!("units={n}")).expect("units=N parses")]
}

fn cyclic(source: &Source, n: usize) -> Mobility {
    let CyclicLoad::Symmetric(ring) = load_cyclic(source, &units(n)).expect("the ring loads")
    else {
        panic!("the TSDAM ring is symmetric");
    };
    cyclic_mobility(&ring, DEFAULT_RANK_TOLERANCE)
        .expect("the cyclic decision")
        .0
}

fn general(source: &Source, n: usize) -> Mobility {
    let m = load(source, &units(n)).expect("the ring expands");
    let t = Topology::new(&m);
    Mobility::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, Par::Seq).expect("mobility")
}

fn bench_cyclic(c: &mut Criterion) {
    let source = ring_source();
    for n in [20, 400] {
        let (a, b) = (cyclic(&source, n), general(&source, n));
        assert_eq!((a.rank, a.mobility), (b.rank, b.mobility), "units={n}");
    }
    let mut group = c.benchmark_group("cyclic");
    group.warm_up_time(Duration::from_millis(500));
    for n in [20, 400, 4000, 40000] {
        let m = cyclic(&source, n);
        assert_eq!(m.mobility, 1, "units={n}");
        assert!(
            m.rank_warning().is_none(),
            "units={n}: {:?}",
            m.rank_warning()
        );
        eprintln!(
            "cyclic units={n}: joints {}, rank {}, smallest kept {:.3e}, largest dropped {:.3e}",
            m.joints,
            m.rank,
            m.smallest_kept_sigma.unwrap_or(f64::NAN),
            m.largest_dropped_sigma.unwrap_or(f64::NAN)
        );
        group.sample_size(if n >= 4000 { 10 } else { 20 });
        group.bench_with_input(BenchmarkId::new("decision", n), &n, |b, &n| {
            b.iter(|| black_box(cyclic(&source, n)))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("general");
    group.warm_up_time(Duration::from_millis(500));
    group.sample_size(10);
    for n in [20, 400] {
        group.bench_with_input(BenchmarkId::new("decision", n), &n, |b, &n| {
            b.iter(|| black_box(general(&source, n)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_cyclic);
criterion_main!(benches);
